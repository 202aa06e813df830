# `speechface export gltf` on the default head's rig (10 PCA targets + 2 lids) with a small CSV animation (no jaw
# column: the jaw follows the weights; frame 3's w1 lies beyond the rig's range): a binary
# glTF comes out. Where assimp is installed, an independent importer reads its meshes,
# joints and animation; where Blender is, it plays frames 2 and 3 and its meshes must be
# the glTF's (gltf_blender_check.py). Then an animation with more components than the rig
# fails, naming the file, and writes nothing.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/anim.csv "frame,time,w1,w2,w3,w4,w5
0,0,0,0,0,0,0
1,0.04,6,-2,1,0,0
2,0.08,12,-4,2,1,-1
3,0.12,-3,1,0,0,2
")
execute_process(COMMAND ${SPEECHFACE} export gltf --rig ${SOURCE}/assets/head/rig --anim ${OUT}/anim.csv
                        --out ${OUT}/head.glb --level 1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "head.glb: [0-9]+ bytes, 12 primitives, .* 14 morph targets, 4 frames")
  message(FATAL_ERROR "export gltf failed (${rc}): ${out}${err}")
endif()
file(READ ${OUT}/head.glb magic LIMIT 8 HEX)
if(NOT magic STREQUAL "676c544602000000")  # "glTF", version 2
  message(FATAL_ERROR "head.glb does not start with the glTF magic: '${magic}'")
endif()
if(ASSIMP)
  execute_process(COMMAND ${ASSIMP} info ${OUT}/head.glb RESULT_VARIABLE rc OUTPUT_VARIABLE info ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT info MATCHES "Meshes: +12\n" OR NOT info MATCHES "Animations: +1\n"
     OR NOT info MATCHES "\\(head-0\\): \\[[0-9]+ / 4 / [0-9]+")
    message(FATAL_ERROR "assimp could not read head.glb as expected (${rc}):\n${info}${err}")
  endif()
endif()
if(BLENDER)
  foreach(frame 2 3)
    execute_process(COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1
                            --python ${CMAKE_CURRENT_LIST_DIR}/gltf_blender_check.py -- ${OUT}/head.glb ${frame} 25
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(out MATCHES "blender-check: skipped")
      message(STATUS "Blender check skipped: Blender's Python has no NumPy")
    elseif(NOT rc EQUAL 0 OR NOT out MATCHES "blender-check: head frame ${frame}:"
           OR NOT out MATCHES "blender-check: head_rigid frame ${frame}:")
      message(FATAL_ERROR "Blender did not play head.glb as glTF defines it (frame ${frame}, ${rc}):\n${out}${err}")
    endif()
  endforeach()
endif()

file(WRITE ${OUT}/seven.csv "frame,time,w1,w2,w3,w4,w5,w6,w7\n0,0,0,0,0,0,0,0,0\n")
execute_process(COMMAND ${SPEECHFACE} export gltf --rig ${SOURCE}/assets/head/rig --anim ${OUT}/seven.csv
                        --out ${OUT}/seven.glb --level 0
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "seven.csv: 7 components, but the rig .* has 5" OR EXISTS ${OUT}/seven.glb)
  message(FATAL_ERROR "a mismatched animation was not refused clearly (${rc}): ${err}")
endif()
