#include "render/test_scene.h"

#include <string>

#include "render/render_job.h"
#include "scene/scene.h"
#include "vk/compute.h"

namespace speechface::render {

Image render_test_scene(const vk::Context& ctx, int width, int height, float time) {
  if (width <= 0 || height <= 0) throw Error("test scene: width and height must be positive");
  const size_t n = static_cast<size_t>(width) * height;
  vk::Buffer rgba(ctx, n * 4 * sizeof(float));
  vk::Buffer depth(ctx, n * sizeof(float));
  struct {
    uint32_t width, height;
    float time;
  } params{static_cast<uint32_t>(width), static_cast<uint32_t>(height), time};
  vk::ComputePipeline pipeline(ctx, "test_scene.comp", 2, sizeof(params));
  ctx.run_commands([&](VkCommandBuffer cmd) {
    const vk::Buffer* buffers[] = {&rgba, &depth};
    pipeline.dispatch(cmd, buffers, &params, (params.width + 7) / 8, (params.height + 7) / 8);
    vk::compute_to_compute_barrier(cmd);
  });

  Image image;
  image.width = width;
  image.height = height;
  image.channels = {"R", "G", "B", "A", "Z"};
  image.pixels.resize(n * 5);
  auto c = rgba.as<float>();
  auto z = depth.as<float>();
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) image.pixels[i * 5 + k] = c[i * 4 + k];
    image.pixels[i * 5 + 4] = z[i];
  }
  return image;
}

void render_test_scene_frames(const std::filesystem::path& out, int width, int height, int frames, bool resume,
                              const std::function<void(const std::filesystem::path&)>& written) {
  prepare_output_folder(out, resume);
  vk::Context ctx;
  for (int f = 0; f < frames; ++f) {
    const std::filesystem::path path = out / scene::frame_file_name("frame_{:04d}.exr", f);
    if (resume && std::filesystem::exists(path)) continue;
    const Image image = render_test_scene(ctx, width, height, static_cast<float>(f) / 25.0f);
    write_exr(path, image,
              {.metadata = frame_provenance(f, "builtin:test", ctx.info().name,
                                            ctx.info().driver_name + " " + ctx.info().driver_info)});
    if (written) written(path);
  }
}

}  // namespace speechface::render
