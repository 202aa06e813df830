# Every third-party package, found through its real CMake config or pkg-config.
# Two Debian 12 packaging traps are worked around here (see ARCHITECTURE.md).
find_package(PkgConfig REQUIRED)

find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(Imath CONFIG REQUIRED)  # half floats of the render targets (comes with OpenEXR)
find_package(tinyobjloader CONFIG REQUIRED)
# glTF export (src/export). Debian builds tinygltf as a shared library (README.Debian), so
# no TINYGLTF_IMPLEMENTATION here and its bundled-JSON/stb choices stay inside it.
find_package(TinyGLTF CONFIG REQUIRED)
# Users' character rigs in FBX, COLLADA and the rest (src/retarget), converted to glTF by it.
# Not through assimp's CMake target: it links libdraco directly, and Debian's libdraco
# carries its own copy of tinygltf's symbols, which a direct link puts ahead of
# libtinygltf's (TinyGLTF::LoadBinaryFromFile then jumps into draco's copy and crashes).
# Linked alone, libassimp pulls libdraco in behind every direct library.
find_path(ASSIMP_INCLUDE_DIR assimp/Importer.hpp REQUIRED)
find_library(ASSIMP_LIBRARY assimp REQUIRED)
add_library(sf::assimp INTERFACE IMPORTED)
target_include_directories(sf::assimp INTERFACE ${ASSIMP_INCLUDE_DIR})
target_link_libraries(sf::assimp INTERFACE ${ASSIMP_LIBRARY})

# Audio in (libsndfile: WAV/FLAC/OGG headers and samples) and resampling (libsamplerate).
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)  # the corpus generator's speech

# Cryptomatte's ids: MurmurHash3_x86_32 of each name, as the specification prescribes.
pkg_check_modules(MURMURHASH REQUIRED IMPORTED_TARGET libmurmurhash)

# OpenImageIO's CMake config drags in /usr/include/opencv4; its pkg-config file does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(sf::openimageio INTERFACE IMPORTED)
target_link_libraries(sf::openimageio INTERFACE PkgConfig::OIIO)

# OpenSubdiv's CMake config names static libraries Debian does not ship.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
add_library(sf::opensubdiv INTERFACE IMPORTED)
target_include_directories(sf::opensubdiv INTERFACE ${OPENSUBDIV_INCLUDE_DIR})
target_link_libraries(sf::opensubdiv INTERFACE ${OPENSUBDIV_CPU_LIBRARY})

if(SPEECHFACE_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(SPEECHFACE_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()

# PocketSphinx (words/). Debian 12's pocketsphinx.pc names /usr/include/sphinxbase, which the
# package does not ship (its headers are under the multiarch folder, which the compiler
# searches anyway), so CMake refuses the pkg-config target: a small target of our own.
find_path(POCKETSPHINX_INCLUDE_DIR pocketsphinx.h PATH_SUFFIXES pocketsphinx REQUIRED)
find_library(POCKETSPHINX_LIBRARY pocketsphinx REQUIRED)
find_library(SPHINXBASE_LIBRARY sphinxbase REQUIRED)
add_library(sf::pocketsphinx INTERFACE IMPORTED)
target_include_directories(sf::pocketsphinx INTERFACE ${POCKETSPHINX_INCLUDE_DIR})
target_link_libraries(sf::pocketsphinx INTERFACE ${POCKETSPHINX_LIBRARY} ${SPHINXBASE_LIBRARY})
