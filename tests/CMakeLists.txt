# Support code every test program links, and the end-to-end tests of the binary.
add_library(speechface_testing STATIC testing.cpp)
target_include_directories(speechface_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(speechface_testing PUBLIC GTest::gtest)

# e2e: the real binary, as a user runs it.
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
add_test(NAME e2e.bad_option COMMAND speechface render --test-scene --width 0)
set_tests_properties(e2e.bad_option PROPERTIES LABELS e2e WILL_FAIL TRUE)

# Marker files and corpus folders (src/corpus). The real C3D files live in ../shared/data.
set(SPEECHFACE_C3D_DIR ${PROJECT_SOURCE_DIR}/../shared/data/c3d)
if(EXISTS ${SPEECHFACE_C3D_DIR}/Qualisys.c3d)
  add_test(NAME e2e.markers_info_qualisys COMMAND speechface markers info ${SPEECHFACE_C3D_DIR}/Qualisys.c3d --format json)
  set_tests_properties(e2e.markers_info_qualisys PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "\"markers\": 55,[ \n]+\"rate\": 200.0,[ \n]+\"frames\": 340,[ \n]+\"first_frame\": 705")
  add_test(NAME e2e.markers_info_optotrak COMMAND speechface markers info ${SPEECHFACE_C3D_DIR}/Optotrak.c3d)
  set_tests_properties(e2e.markers_info_optotrak PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "markers: 54\nrate: 30.0\n.*declared_frames: 1149")
endif()
add_test(NAME e2e.corpus_check_not_a_corpus COMMAND speechface corpus check ${CMAKE_CURRENT_BINARY_DIR}/no-such-corpus)
set_tests_properties(e2e.corpus_check_not_a_corpus PROPERTIES LABELS e2e WILL_FAIL TRUE)

# The corpus generator (docs/corpus-model.md): a 20-utterance corpus per language, checked.
foreach(lang en ja)
  add_test(NAME e2e.corpus_make_${lang}
           COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_corpus_${lang}
                   -DLANG=${lang} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/corpus_make.cmake)
  set_tests_properties(e2e.corpus_make_${lang} PROPERTIES LABELS e2e)
endforeach()
add_test(NAME e2e.corpus_make_bad_language COMMAND speechface corpus make --lang de --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_corpus_de)
set_tests_properties(e2e.corpus_make_bad_language PROPERTIES LABELS e2e WILL_FAIL TRUE)
