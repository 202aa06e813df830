# -DSPEECHFACE_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer for every target.
if(SPEECHFACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# -DSPEECHFACE_FUZZ=ON (clang): every library instrumented for libFuzzer, with ASan + UBSan;
# the fuzz targets link the fuzzer's main (tests/fuzz/CMakeLists.txt).
if(SPEECHFACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPEECHFACE_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
