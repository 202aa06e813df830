// A real compute pass on the machine's Vulkan device (lavapipe here and in CI),
// checked element by element against the same arithmetic on the CPU.
#include "vk/compute.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "testing.h"

namespace speechface::vk {

TEST(Context, FindsADeviceWithAName) {
  std::string why;
  auto ctx = testing::try_create<Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  EXPECT_FALSE(ctx->info().name.empty());
  EXPECT_GE(VK_API_VERSION_MINOR(ctx->info().api_version), 3u) << ctx->info().api_version_string();
}

TEST(ComputePipeline, ScalesABufferLikeTheCpu) {
  std::string why;
  auto ctx = testing::try_create<Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);

  const uint32_t n = 10007;  // not a multiple of the work-group size: the tail must be handled
  std::vector<float> x(n);
  for (uint32_t i = 0; i < n; ++i) x[i] = static_cast<float>(i % 97) * 0.25f - 7.0f;
  Buffer in(*ctx, n * sizeof(float));
  Buffer out(*ctx, (n + 64) * sizeof(float));
  in.upload<float>(x);
  auto y = out.as<float>();
  std::fill(y.begin(), y.end(), -12345.0f);

  struct { float a, b; uint32_t count; } params{1.5f, 0.001f, n};
  ComputePipeline pipeline(*ctx, "scale_buffer.comp", 2, sizeof(params));
  ctx->run_commands([&](VkCommandBuffer cmd) {
    const Buffer* buffers[] = {&in, &out};
    pipeline.dispatch(cmd, buffers, &params, (n + 63) / 64);
    compute_to_compute_barrier(cmd);
  });

  for (uint32_t i = 0; i < n; ++i) {
    const float expected = params.a * x[i] + params.b * static_cast<float>(i);
    ASSERT_NEAR(y[i], expected, 1e-5f * std::max(1.0f, std::abs(expected))) << "element " << i;
  }
  for (uint32_t i = n; i < n + 64; ++i) ASSERT_EQ(y[i], -12345.0f) << "wrote past the end at " << i;
}

TEST(ComputePipeline, UnknownShaderIsAClearError) {
  std::string why;
  auto ctx = testing::try_create<Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  try {
    ComputePipeline p(*ctx, "no_such.comp", 1, 0);
    FAIL() << "created a pipeline from a missing shader";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such.comp"), std::string::npos);
  }
}

}  // namespace speechface::vk
