# Support code every test program links, and the end-to-end tests of the binary.
add_library(speechface_testing STATIC testing.cpp)
target_include_directories(speechface_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(speechface_testing PUBLIC speechface_core GTest::gtest)
# Tests read the committed assets/ (shipped model, heads) from the source tree.
target_compile_definitions(speechface_testing PUBLIC SPEECHFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# e2e: the real binary, as a user runs it.
# Every module includes only the modules it links (CMakeLists.txt DEPS): e.g. export/ and
# head/ reach neither Vulkan, OpenImageIO nor the face model; markers/ not espeak-ng.
add_test(NAME unit.layering COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(unit.layering PROPERTIES LABELS unit)
add_test(NAME e2e.help COMMAND speechface --help)
set_tests_properties(e2e.help PROPERTIES LABELS e2e PASS_REGULAR_EXPRESSION "doctor.*render|render.*doctor")
add_test(NAME e2e.version COMMAND speechface --version)
set_tests_properties(e2e.version PROPERTIES LABELS e2e PASS_REGULAR_EXPRESSION "speechface ${PROJECT_VERSION}")
add_test(NAME e2e.doctor COMMAND speechface doctor)
set_tests_properties(e2e.doctor PROPERTIES LABELS "e2e;gpu" PASS_REGULAR_EXPRESSION "would use")
add_test(NAME e2e.render_test_scene
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_render
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/render_test_scene.cmake)
set_tests_properties(e2e.render_test_scene PROPERTIES LABELS "e2e;gpu")
add_test(NAME e2e.render_scene
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_scene
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/render_scene.cmake)
set_tests_properties(e2e.render_scene PROPERTIES LABELS "e2e;gpu")
add_test(NAME e2e.bad_option COMMAND speechface render --test-scene --width 0)
# The method a scene names is checked against the face model's registry (production/, not scene/)
# before any work, with the scene's file:line and a suggestion.
add_test(NAME e2e.scene_bad_method COMMAND sh -c
  "sed -e 's/^model = .*/&\\nmethod = \"psv-mgee\"/' -e 's|\"[.][.]/|\"${PROJECT_SOURCE_DIR}/|g' ${PROJECT_SOURCE_DIR}/scenes/demo.toml > bad_method.toml && $<TARGET_FILE:speechface> render bad_method.toml"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(e2e.scene_bad_method PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "bad_method.toml:[0-9]+:10: \\[animation\\] method: .*got \"psv-mgee\" \\(did you mean 'psv-mge'\\?\\)")
set_tests_properties(e2e.bad_option PROPERTIES LABELS e2e WILL_FAIL TRUE)

# Rigs made from real third-party data, for tests that need a real head.
add_library(speechface_fixtures STATIC fixtures/makehuman_rig.cpp)
target_include_directories(speechface_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(speechface_fixtures PUBLIC speechface_rig)
speechface_warnings(speechface_fixtures)

# Golden-image comparison (tests/golden.h), for the render goldens and the e2e goldens.
add_library(speechface_golden STATIC golden.cpp)
target_include_directories(speechface_golden PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(speechface_golden PUBLIC speechface_core sf::openimageio tomlplusplus::tomlplusplus GTest::gtest)
target_compile_definitions(speechface_golden PRIVATE SPEECHFACE_BINARY_DIR="${PROJECT_BINARY_DIR}")
speechface_warnings(speechface_golden)

# Golden images: tests/render/<case>/{scene.toml, ref/*.exr}; tools/bless-goldens re-blesses.
add_executable(test_render_golden render/golden_test.cpp render/real_head_test.cpp render/compositing_test.cpp)
target_link_libraries(test_render_golden PRIVATE speechface_render speechface_fixtures speechface_golden
                      speechface_testing GTest::gtest_main)
target_compile_definitions(test_render_golden PRIVATE SPEECHFACE_BINARY_DIR="${PROJECT_BINARY_DIR}")
speechface_warnings(test_render_golden)
gtest_discover_tests(test_render_golden PROPERTIES LABELS gpu
                     ENVIRONMENT "SPEECHFACE_SHARED=${PROJECT_SOURCE_DIR}/../shared" DISCOVERY_TIMEOUT 60)

# One golden case again with the Khronos validation layer on (SPEECHFACE_VK_VALIDATION=1,
# vk/context.h): it must match its references and the layer must report nothing. The
# pass expression wants both the gtest summary and the layer's "0 message(s)"; any
# warning or error line fails it.
add_test(NAME gpu.validation_layer_golden
         COMMAND test_render_golden --gtest_filter=Cases/Golden.MatchesItsReferences/open_jaw)
set_tests_properties(gpu.validation_layer_golden PROPERTIES LABELS gpu
  ENVIRONMENT "SPEECHFACE_SHARED=${PROJECT_SOURCE_DIR}/../shared;SPEECHFACE_VK_VALIDATION=1"
  PASS_REGULAR_EXPRESSION "PASSED  \\] 1 test.*vulkan validation: 0 message|vulkan validation: 0 message.*PASSED  \\] 1 test"
  FAIL_REGULAR_EXPRESSION "vulkan validation (error|warning)|FAILED|Skipped")

# Marker files and corpus folders (src/corpus). The real C3D files live in ../shared/data.
set(SPEECHFACE_C3D_DIR ${PROJECT_SOURCE_DIR}/../shared/data/c3d)
if(EXISTS ${SPEECHFACE_C3D_DIR}/Qualisys.c3d)
  add_test(NAME e2e.markers_info_qualisys COMMAND speechface markers info ${SPEECHFACE_C3D_DIR}/Qualisys.c3d --format json)
  set_tests_properties(e2e.markers_info_qualisys PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "\"markers\": 55,[ \n]+\"rate\": 200.0,[ \n]+\"frames\": 340,[ \n]+\"first_frame\": 705")
  find_package(Python3 COMPONENTS Interpreter REQUIRED)  # damages a copy of a real C3D
  add_test(NAME e2e.markers_info_bad_utf8
           COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DPYTHON=${Python3_EXECUTABLE}
                   -DC3D=${SPEECHFACE_C3D_DIR}/Qualisys.c3d -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_bad_utf8
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/markers_bad_utf8.cmake)
  set_tests_properties(e2e.markers_info_bad_utf8 PROPERTIES LABELS e2e)
  add_test(NAME e2e.markers_info_optotrak COMMAND speechface markers info ${SPEECHFACE_C3D_DIR}/Optotrak.c3d)
  set_tests_properties(e2e.markers_info_optotrak PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "markers: 54\nrate: 30.0\n.*declared_frames: 1149")
endif()
add_test(NAME e2e.corpus_check_not_a_corpus COMMAND speechface corpus check ${CMAKE_CURRENT_BINARY_DIR}/no-such-corpus)
set_tests_properties(e2e.corpus_check_not_a_corpus PROPERTIES LABELS e2e WILL_FAIL TRUE)
add_test(NAME e2e.hmm_train_align_recognize
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_hmm
                 -DLJSPEECH=${PROJECT_SOURCE_DIR}/../shared/data/ljspeech
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/hmm_train_align_recognize.cmake)
set_tests_properties(e2e.hmm_train_align_recognize PROPERTIES LABELS e2e)
add_test(NAME e2e.hmm_score
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_hmm_score
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/hmm_score.cmake)
set_tests_properties(e2e.hmm_score PROPERTIES LABELS e2e)
add_test(NAME e2e.head_make_same_bytes
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_head_make
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/head_make.cmake)
set_tests_properties(e2e.head_make_same_bytes PROPERTIES LABELS e2e)
add_test(NAME e2e.model_info_missing COMMAND speechface model info ${CMAKE_CURRENT_BINARY_DIR}/no-such-model)
set_tests_properties(e2e.model_info_missing PROPERTIES LABELS e2e WILL_FAIL TRUE)

# The corpus generator (docs/corpus-model.md): a 20-utterance corpus per language, checked.
foreach(lang en ja)
  add_test(NAME e2e.corpus_make_${lang}
           COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_corpus_${lang}
                   -DLANG=${lang} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/corpus_make.cmake)
  set_tests_properties(e2e.corpus_make_${lang} PROPERTIES LABELS e2e)
endforeach()
add_test(NAME e2e.corpus_make_bad_language COMMAND speechface corpus make --lang de --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_corpus_de)
set_tests_properties(e2e.corpus_make_bad_language PROPERTIES LABELS e2e WILL_FAIL TRUE)

# speech -> face: corpus make, hmm train, face train, face eval, animate (seconds).
find_program(SPEECHFACE_FFMPEG ffmpeg)
find_program(SPEECHFACE_GNUPLOT gnuplot)
add_test(NAME e2e.face_train_eval_animate
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_face
                 -DFFMPEG=${SPEECHFACE_FFMPEG} -DGNUPLOT=${SPEECHFACE_GNUPLOT} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/face_train_eval_animate.cmake)
set_tests_properties(e2e.face_train_eval_animate PROPERTIES LABELS e2e)
add_test(NAME e2e.animate_missing_model COMMAND speechface animate ${PROJECT_SOURCE_DIR}/README.md --model ${CMAKE_CURRENT_BINARY_DIR}/no-such-model --out ${CMAKE_CURRENT_BINARY_DIR}/x.json)
set_tests_properties(e2e.animate_missing_model PROPERTIES LABELS e2e WILL_FAIL TRUE)

# Rigging both heads (the default one and MakeHuman's) from the shipped face model.
add_executable(test_rig_heads rig/rig_heads_test.cpp)
target_link_libraries(test_rig_heads PRIVATE speechface_render speechface_rig speechface_testing GTest::gtest_main)
speechface_warnings(test_rig_heads)
gtest_discover_tests(test_rig_heads PROPERTIES LABELS gpu
                     ENVIRONMENT "SPEECHFACE_SHARED=${PROJECT_SOURCE_DIR}/../shared" DISCOVERY_TIMEOUT 60)

# glTF export of the default head (docs/export-format.md); assimp and Blender, where
# installed, read it back (neither is a dependency).
find_program(SPEECHFACE_ASSIMP assimp)
find_program(SPEECHFACE_BLENDER blender)
add_test(NAME e2e.export_gltf
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_gltf
                 -DSOURCE=${PROJECT_SOURCE_DIR} -DASSIMP=${SPEECHFACE_ASSIMP} -DBLENDER=${SPEECHFACE_BLENDER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/export_gltf.cmake)
set_tests_properties(e2e.export_gltf PROPERTIES LABELS e2e)

# Speech -> ARKit track -> a third-party character (Face Cap) speaking, validated.
add_test(NAME e2e.retarget
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/retarget.sh $<TARGET_FILE:speechface> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/e2e_retarget)
set_tests_properties(e2e.retarget PROPERTIES LABELS e2e TIMEOUT 300)

# Audio-driven scenes: speech -> animation -> frames with the shipped model and rig.
add_test(NAME e2e.audio_driven_scene
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_audio
                 -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/audio_scene.cmake)
set_tests_properties(e2e.audio_driven_scene PROPERTIES LABELS "e2e;gpu")

# Lip sync seen in the pictures: generated speech -> animate -> render (the binary) ->
# the mouth open on vowels, closed on bilabials, frames against tests/e2e/mouth/ref.
add_executable(test_e2e_mouth e2e/mouth_test.cpp)
target_link_libraries(test_e2e_mouth PRIVATE speechface_corpus speechface_render speechface_golden speechface_testing
                      GTest::gtest_main)
target_compile_definitions(test_e2e_mouth PRIVATE SPEECHFACE_EXE="$<TARGET_FILE:speechface>")
add_dependencies(test_e2e_mouth speechface)
speechface_warnings(test_e2e_mouth)
gtest_discover_tests(test_e2e_mouth PROPERTIES LABELS "e2e;gpu" DISCOVERY_TIMEOUT 60)

# A user's character speaking the demo sentence: lips, jaw and closures against the method's.
add_executable(test_e2e_character e2e/character_test.cpp)
target_link_libraries(test_e2e_character PRIVATE speechface_pipeline speechface_arkit speechface_character speechface_testing
                      GTest::gtest_main)
speechface_warnings(test_e2e_character)
gtest_discover_tests(test_e2e_character PROPERTIES LABELS e2e
                     ENVIRONMENT "SPEECHFACE_SHARED=${PROJECT_SOURCE_DIR}/../shared" DISCOVERY_TIMEOUT 60)

# Issue 32: the default head's look on make demo's sentence (incisors, teeth light, symmetry, neck).
add_executable(test_e2e_look e2e/look_test.cpp)
target_link_libraries(test_e2e_look PRIVATE speechface_pipeline speechface_render speechface_testing GTest::gtest_main)
speechface_warnings(test_e2e_look)
gtest_discover_tests(test_e2e_look PROPERTIES LABELS "e2e;gpu" DISCOVERY_TIMEOUT 60)

# Faults against the real binary: SIGKILL + --resume, stale partials, two renders at once.
add_executable(test_e2e_faults e2e/faults_test.cpp)
target_link_libraries(test_e2e_faults PRIVATE speechface_core speechface_testing GTest::gtest_main)
target_compile_definitions(test_e2e_faults PRIVATE SPEECHFACE_EXE="$<TARGET_FILE:speechface>")
add_dependencies(test_e2e_faults speechface)
speechface_warnings(test_e2e_faults)
gtest_discover_tests(test_e2e_faults PROPERTIES LABELS "e2e;gpu" DISCOVERY_TIMEOUT 60)

# Hostile and careless inputs against the real binary (issue 35): each refused by name, in
# seconds, with nothing written outside --out and no device node touched.
add_test(NAME e2e.hostile_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/hostile_inputs.sh $<TARGET_FILE:speechface> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/e2e_hostile)
set_tests_properties(e2e.hostile_inputs PROPERTIES LABELS "e2e;gpu" TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "PASSED:" FAIL_REGULAR_EXPRESSION "FAILED:")

# A real single-node Slurm (munged + slurmctld + slurmd as root in a temporary folder)
# renders an audio-driven scene as 3 chunks, byte-identical to one process, also after a
# cancelled chunk; skips with a message where Slurm is missing and CI is unset.
add_test(NAME e2e.slurm_farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/slurm_farm.sh $<TARGET_FILE:speechface> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/e2e_slurm)
set_tests_properties(e2e.slurm_farm PROPERTIES LABELS "e2e;gpu" TIMEOUT 600 RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "PASSED:|SKIPPED:" FAIL_REGULAR_EXPRESSION "FAILED:")

# Real speech meets modelled motion: LJ Speech clips aligned with the shipped HMMs drive
# the articulatory model; the corpus must pass corpus check.
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/ljspeech/wav)
  add_test(NAME e2e.corpus_make_audio_from
           COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/e2e_audio_from' && \
'$<TARGET_FILE:speechface>' corpus make --lang en --audio-from '${PROJECT_SOURCE_DIR}/../shared/data/ljspeech' \
--hmm '${PROJECT_SOURCE_DIR}/assets/model' --train 4 --test 2 --out '${CMAKE_CURRENT_BINARY_DIR}/e2e_audio_from' && \
'$<TARGET_FILE:speechface>' corpus check '${CMAKE_CURRENT_BINARY_DIR}/e2e_audio_from'")
  set_tests_properties(e2e.corpus_make_audio_from PROPERTIES LABELS e2e
                       PASS_REGULAR_EXPRESSION "4 training \\+ 2 test utterances.*0 errors")
endif()
