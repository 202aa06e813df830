# An audio-driven scene with the shipped model and the default head's rig: the render
# animates the speech itself, caches the animation, and renders one frame per 1/fps of
# audio (frame n = time n / fps). Then --resume reuses everything.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND espeak-ng -v en-us -w ${OUT}/speech.wav "Papa bought a map." RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "espeak-ng failed")
endif()
file(WRITE ${OUT}/scene.toml "[output]
folder = \"frames\"
width = 48
height = 36
fps = 25
aovs = [\"beauty\", \"id\"]
[camera]
position = [0, 20, 450]
target = [0, 10, 0]
[head]
rig = \"${SOURCE}/assets/head/rig/rig.json\"
[animation]
audio = \"speech.wav\"
model = \"${SOURCE}/assets/model\"
[render]
subdivision = 0
samples = 1
")
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/scene.toml RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "audio-driven render failed (${rc}): ${out}${err}")
endif()
# Frames expected: the audio's length at 25 fps (soxi-free: from the WAV header's size).
file(SIZE ${OUT}/speech.wav bytes)
math(EXPR samples "(${bytes} - 44) / 2")  # espeak-ng writes 16-bit mono, 22050 Hz
math(EXPR expected "(${samples} * 25 + 11025) / 22050")
file(GLOB frames ${OUT}/frames/frame_*.exr)
list(LENGTH frames n)
math(EXPR low "${expected} - 1")
math(EXPR high "${expected} + 1")
if(n LESS low OR n GREATER high OR NOT EXISTS ${OUT}/frames/animation.json)
  message(FATAL_ERROR "expected ${expected} frames (+-1) and frames/animation.json, got ${n}: ${out}")
endif()
execute_process(COMMAND ${SPEECHFACE} render ${OUT}/scene.toml --resume RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "rendered 0 frames \\(${n} skipped\\)")
  message(FATAL_ERROR "--resume redid work: ${out}")
endif()
