#include "render/test_scene.h"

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

}  // namespace speechface::render
