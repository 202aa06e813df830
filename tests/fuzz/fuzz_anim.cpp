// ANIM files (per-frame face weights), JSON or CSV by FUZZ_ANIM_EXT.
#include "fuzz_input.h"
#include "scene/animation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, std::string("anim.") + FUZZ_ANIM_EXT);
  return fuzz::expect_clear_errors([&] { scene::read_animation(path); });
}
