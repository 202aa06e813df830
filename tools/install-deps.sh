#!/usr/bin/env bash
# The one list of Debian packages speechface needs to build, test and run.
# Installs only what is missing; prints nothing when everything is present.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config make git ccache
  # design card: Vulkan (lavapipe), glslang, GLM, OpenSubdiv, OpenImageIO, Eigen
  mesa-vulkan-drivers libvulkan-dev vulkan-tools glslang-tools glslang-dev spirv-tools
  vulkan-validationlayers  # SPEECHFACE_VK_VALIDATION=1 and its CI test
  libglm-dev libosd-dev libopenimageio-dev openimageio-tools libeigen3-dev
  # audio, text front end, file formats, command line
  libsndfile1-dev libsamplerate0-dev libespeak-ng-dev espeak-ng
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libtinyobjloader-dev
  libtinygltf-dev  # `export gltf` (src/export)
  libassimp-dev  # `retarget`: users' FBX/glTF characters (src/retarget)
  libmurmurhash-dev  # Cryptomatte ids (MurmurHash3_x86_32, src/render/cryptomatte)
  # tests, benchmarks, reference tools, previews
  libgtest-dev libgmock-dev libbenchmark-dev sptk ffmpeg bc python3
  libyaml-cpp-dev  # a real YAML reader for the farm test (the Open Job Description template)
  gnuplot-nox  # `face eval --plot` (PNG via pngcairo)
  python3-yaml  # the Slurm e2e test reads the Open Job Description template back
  assimp-utils  # an independent glTF reader for the export e2e test
  pocketsphinx pocketsphinx-en-us  # the peer phone recogniser in bench_hmm, and the data of words/
  libpocketsphinx-dev libsphinxbase-dev  # words/: speaker-independent word recognition (animate --recognizer words)
  pocketsphinx-testdata  # other speakers' recordings for tools/bench/other_voices.sh
  flite  # four more (synthetic) voices: tools/make-flite-voices, the script check's calibration
  slurm-wlm munge  # `farm slurm` and its single-node cluster test (tests/e2e/slurm_farm.sh)
  clang libclang-rt-14-dev  # make fuzz: libFuzzer with ASan + UBSan (tools/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The Khronos glTF validator (npm's gltf-validator, not in Debian) for the retarget e2e test,
# into tools/.npm (ignored by git), where npm is installed; the test says when it is absent.
validator_dir="$(dirname "$0")/.npm"
if command -v npm >/dev/null && [ ! -d "$validator_dir/node_modules/gltf-validator" ]; then
  echo "install-deps: npm install gltf-validator (tools/.npm)"
  mkdir -p "$validator_dir"
  npm install --silent --no-audit --no-fund --prefix "$validator_dir" gltf-validator@2.0.0-dev.3.10 >/dev/null ||
    echo "install-deps: warning: npm could not install gltf-validator; the retarget e2e test will say so" >&2
fi
