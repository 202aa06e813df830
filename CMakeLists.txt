cmake_minimum_required(VERSION 3.25)
project(speechface VERSION 0.1.0 DESCRIPTION "Speech to a rendered talking 3-D face" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SPEECHFACE_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SPEECHFACE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SPEECHFACE_TESTS "Build the GoogleTest suites" ON)
option(SPEECHFACE_BENCH "Build the Google Benchmark programs" ON)
option(SPEECHFACE_FUZZ "Build the libFuzzer targets (clang; tools/fuzz.sh)" OFF)

# ccache (from tools/install-deps.sh) makes the rebuild after a pull or a branch switch cheap.
find_program(SPEECHFACE_CCACHE ccache)
if(SPEECHFACE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SPEECHFACE_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Warnings)
include(Sanitizers)
include(Shaders)
include(Modules)

if(SPEECHFACE_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

configure_file(src/core/version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)

# Modules in dependency order: each may use only those listed before it
# (../shared/design/ARCHITECTURE.md). Tests beside the code: src/<m>/*_test.cpp.
speechface_module(core   DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json TEST_LABEL unit)
speechface_module(audio  DEPS speechface_core Eigen3::Eigen PkgConfig::SNDFILE PkgConfig::SAMPLERATE TEST_LABEL unit)
speechface_module(hmm    DEPS speechface_audio Eigen3::Eigen TEST_LABEL unit)
# Marker files (TRC, C3D, CSV), gap filling, head-motion removal: no espeak-ng.
speechface_module(markers DEPS speechface_core Eigen3::Eigen TEST_LABEL unit)
speechface_module(corpus DEPS speechface_markers speechface_hmm speechface_core Eigen3::Eigen tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                         PkgConfig::SNDFILE PkgConfig::SAMPLERATE PkgConfig::ESPEAK TEST_LABEL unit)
speechface_module(face   DEPS speechface_core Eigen3::Eigen nlohmann_json::nlohmann_json TEST_LABEL unit)
speechface_shader_library(speechface_shaders ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
# The CPU half of the deformable head: meshes (OBJ), OpenSubdiv refinement, rig.json and
# HeadGeometry with its CPU morph; no Vulkan, no OpenImageIO, no face model.
speechface_module(head   DEPS speechface_core Eigen3::Eigen glm::glm tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json
                         sf::opensubdiv TEST_LABEL unit)
# Making a rig, and the heads it is made on: the default heads (procedural, MakeHuman's), their
# marker binding, and the rig builder (difference shapes and jaw from the face model). Why the
# rig *file* (head::Rig, rig.json) is not here: the renderer and the glTF exporter read it and
# must not link the face model, so its type and reader sit one level down, in head/; rig/
# writes what head/ reads. The head makers are here, not in head/, because they make the
# binding (rig/binding.h) the rig builder consumes: authoring on one side, reading on the other.
speechface_module(rig    DEPS speechface_head speechface_face Eigen3::Eigen nlohmann_json::nlohmann_json TEST_LABEL unit)
speechface_module(vk     DEPS speechface_core speechface_shaders Vulkan::Vulkan TEST_LABEL gpu)
speechface_module(scene  DEPS speechface_core glm::glm tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json TEST_LABEL unit)
# A user's character file (glTF, FBX, ... through assimp) as a rig: its meshes and morph targets.
speechface_module(character DEPS speechface_head sf::assimp sf::openimageio glm::glm TEST_LABEL unit)
speechface_module(render DEPS speechface_vk speechface_scene speechface_head speechface_character sf::openimageio Imath::Imath glm::glm
                  nlohmann_json::nlohmann_json PkgConfig::MURMURHASH TEST_LABEL gpu)
# ARKit / Oculus weights from the method's face on the default head, and their file formats.
speechface_module(arkit  DEPS speechface_rig speechface_scene Eigen3::Eigen nlohmann_json::nlohmann_json TEST_LABEL unit)
speechface_module(export DEPS speechface_head speechface_scene TinyGLTF::TinyGLTF TEST_LABEL unit)
# A user's character (glTF, or FBX and the rest through assimp) with the ARKit track's
# morph-weight animation added.
speechface_module(retarget DEPS speechface_arkit speechface_character TinyGLTF::TinyGLTF sf::assimp TEST_LABEL unit)
# The jobs from audio to animation (model folder, animate, train_face, evaluate): above the
# speech and face modules and scene/, below app/.
# PocketSphinx word recognition (English, speaker-independent): below pipeline/, which aligns
# the words' phones with our HMMs.
speechface_module(words DEPS speechface_audio sf::pocketsphinx TEST_LABEL unit)
speechface_module(pipeline DEPS speechface_corpus speechface_hmm speechface_face speechface_scene speechface_words
                  TEST_LABEL unit)
# A scene from its inputs to its frames: an audio-driven scene's animation (pipeline/), a
# character's ARKit shapes (arkit/), then the render (render/); what `render` and every farm
# chunk run.
speechface_module(production DEPS speechface_pipeline speechface_arkit speechface_character speechface_render
                  TEST_LABEL gpu)
# Job templates for render farms (Slurm arrays, Open Job Description), the frame scan, and a
# scene's farm job planned from its file (through production/).
speechface_module(farm DEPS speechface_production speechface_render speechface_scene sf::openimageio TEST_LABEL unit)
if(TARGET test_farm)
  # The Open Job Description template is read back by a real YAML parser.
  find_package(yaml-cpp REQUIRED)
  target_link_libraries(test_farm PRIVATE yaml-cpp)
endif()
if(TARGET test_export)
  # The exporter's tests load back the default head (assets/) and the MakeHuman test rig.
  target_link_libraries(test_export PRIVATE speechface_fixtures)
endif()

add_executable(speechface src/app/main.cpp src/app/doctor.cpp src/app/render_command.cpp
  src/app/markers_command.cpp src/app/corpus_command.cpp src/app/corpus_make_command.cpp
  src/app/hmm_score_command.cpp src/app/hmm_command.cpp
  src/app/model_command.cpp src/app/head_command.cpp src/app/rig_command.cpp
  src/app/face_command.cpp src/app/animate_command.cpp
  src/app/export_command.cpp src/app/farm_command.cpp src/app/arkit_command.cpp)
target_link_libraries(speechface PRIVATE speechface_farm speechface_production speechface_pipeline speechface_arkit speechface_retarget speechface_export speechface_render speechface_corpus speechface_hmm speechface_face speechface_rig
                      sf::opensubdiv Eigen3::Eigen CLI11::CLI11)
target_include_directories(speechface PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
speechface_warnings(speechface)

if(SPEECHFACE_TESTS)
  add_subdirectory(tests)
endif()
if(SPEECHFACE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SPEECHFACE_BENCH)
  add_subdirectory(tools/bench)
endif()
