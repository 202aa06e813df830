# speechface_module(name DEPS ... TEST_LABEL label)
# A module is src/<name>/: its *.cpp (but *_test.cpp) form the static library
# speechface_<name>; its *_test.cpp files form the test program test_<name>,
# registered with ctest under the label given.
function(speechface_module name)
  cmake_parse_arguments(M "" "TEST_LABEL" "DEPS" ${ARGN})
  set(dir ${PROJECT_SOURCE_DIR}/src/${name})
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  file(GLOB tests CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  list(REMOVE_ITEM sources ${tests})
  add_library(speechface_${name} STATIC ${sources})
  target_include_directories(speechface_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(speechface_${name} PUBLIC ${M_DEPS} Threads::Threads)
  speechface_warnings(speechface_${name})
  if(SPEECHFACE_TESTS AND tests)
    add_executable(test_${name} ${tests})
    target_link_libraries(test_${name} PRIVATE speechface_${name} speechface_testing GTest::gtest_main)
    speechface_warnings(test_${name})
    gtest_discover_tests(test_${name}
      PROPERTIES LABELS ${M_TEST_LABEL}
                 ENVIRONMENT "SPEECHFACE_SHARED=${PROJECT_SOURCE_DIR}/../shared"
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
