# The real binary on a scene file: an OBJ cube (two groups) rendered for frames 0-2,
# every EXR readable by oiiotool with the scene's metadata; then --resume renders
# nothing new; then a typo in the scene fails with file:line and a suggestion.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/cube.obj "g skin
v -50 -50 -50
v 50 -50 -50
v -50 50 -50
v 50 50 -50
v -50 -50 50
v 50 -50 50
v -50 50 50
v 50 50 50
f 1 3 4 2
f 5 6 8 7
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
g eye_left
f 2 4 8 6
")
file(WRITE ${OUT}/scene.toml "[output]
folder = \"frames\"
width = 64
height = 48
first_frame = 0
last_frame = 2
[camera]
position = [120, 90, 300]
fov = 40
[[light]]
direction = [0.3, 0.5, 1]
shadow = true
[head]
rig = \"cube.obj\"
[render]
subdivision = 2
samples = 4
")
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/scene.toml RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (${rc}): ${out}${err}")
endif()
foreach(f 0000 0001 0002)
  execute_process(COMMAND oiiotool --info -v ${OUT}/frames/frame_${f}.exr OUTPUT_VARIABLE info RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT info MATCHES "64 x +48" OR NOT info MATCHES "speechface:scene_hash")
    message(FATAL_ERROR "frame ${f} unreadable or without metadata:\n${info}")
  endif()
endforeach()
file(REMOVE ${OUT}/frames/frame_0001.exr)
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/scene.toml --resume --frames 0-2 RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "rendered 1 frames \\(2 skipped\\)")
  message(FATAL_ERROR "--resume did not skip the finished frames: ${out}")
endif()
# A range past the scene's last frame is refused (issue 35: a still rendered 10^8 copies).
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/scene.toml --frames 0-3 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "lies outside the scene's frames 0-2")
  message(FATAL_ERROR "--frames past the scene's end was not refused (${rc}): ${err}")
endif()
file(READ ${OUT}/scene.toml text)
string(REPLACE "samples = 4" "smaples = 4" text "${text}")
file(WRITE ${OUT}/bad.toml "${text}")
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/bad.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad.toml:[0-9]+:1: unknown key 'smaples' in \\[render\\] \\(did you mean 'samples'\\?\\)")
  message(FATAL_ERROR "a typo was not reported clearly (${rc}): ${err}")
endif()
