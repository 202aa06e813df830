// The built-in test scene (an analytically traced sphere on a plane): renders on any
// Vulkan device with no assets, for `make demo` bootstrap and the GPU self-test.
#pragma once
#include "render/exr.h"
#include "vk/context.h"

namespace speechface::render {

// RGBA (linear) + Z; `time` in seconds moves nothing yet but is passed for animation.
Image render_test_scene(const vk::Context& ctx, int width, int height, float time = 0.0f);

}  // namespace speechface::render
