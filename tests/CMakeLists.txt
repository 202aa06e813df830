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
add_test(NAME e2e.hmm_train_align_recognize
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_hmm
                 -DLJSPEECH=${PROJECT_SOURCE_DIR}/../shared/data/ljspeech
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/hmm_train_align_recognize.cmake)
set_tests_properties(e2e.hmm_train_align_recognize PROPERTIES LABELS e2e)
add_test(NAME e2e.hmm_score
         COMMAND ${CMAKE_COMMAND} -DSPEECHFACE=$<TARGET_FILE:speechface> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_hmm_score
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/hmm_score.cmake)
set_tests_properties(e2e.hmm_score PROPERTIES LABELS e2e)
