// Scene TOML, parsed from memory as `speechface render` reads it (paths are not opened).
#include <string_view>

#include "fuzz_input.h"
#include "scene/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  return fuzz::expect_clear_errors([&] { scene::parse_scene(text, "/fuzz/scene.toml"); });
}
