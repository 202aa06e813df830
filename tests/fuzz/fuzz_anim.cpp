// ANIM files (per-frame face weights), JSON or CSV by FUZZ_ANIM_EXT. An animation that reads
// must hold to its limits (scene/animation.h, issue 35): a rate a render can reach and face
// numbers that keep the morph finite; the checks abort on one that does not.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.h"
#include "scene/animation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const auto path = fuzz::write_input(data, size, std::string("anim.") + FUZZ_ANIM_EXT);
  return fuzz::expect_clear_errors([&] {
    const scene::Animation a = scene::read_animation(path);
    bool ok = a.fps >= scene::kMinAnimationFps && a.fps <= scene::kMaxAnimationFps && std::isfinite(a.duration());
    for (const scene::FaceState& f : a.frames) {
      ok = ok && std::abs(f.jaw_radians) <= 2.0f;
      for (const float w : f.weights) ok = ok && std::abs(w) <= scene::kMaxFaceWeight;
    }
    if (!ok) {
      std::fprintf(stderr, "finding: an animation that reads breaks its limits (fps %g)\n", a.fps);
      std::abort();
    }
  });
}
