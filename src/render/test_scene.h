// The built-in test scene (an analytically traced sphere on a plane): renders on any
// Vulkan device with no assets, for `make demo` bootstrap and the GPU self-test.
#pragma once
#include <filesystem>
#include <functional>

#include "render/exr.h"
#include "vk/context.h"

namespace speechface::render {

// RGBA (linear) + Z; `time` in seconds moves nothing yet but is passed for animation.
Image render_test_scene(const vk::Context& ctx, int width, int height, float time = 0.0f);

// `render --test-scene`: frames 0..frames-1 at 25 fps into OUT/frame_NNNN.exr, each with the
// version, frame and Vulkan device in its metadata; OUT is prepared as a render's
// (prepare_output_folder), and with `resume` a frame already there is kept. `written` gets
// each frame's path as it is written. Throws Error.
void render_test_scene_frames(const std::filesystem::path& out, int width, int height, int frames, bool resume,
                              const std::function<void(const std::filesystem::path&)>& written = {});

}  // namespace speechface::render
