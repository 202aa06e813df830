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

// The group count read from a buffer on the device (as the renderer's shading pass reads
// the covered tiles' count), and a specialization constant folded into the shader.
TEST(ComputePipeline, DispatchesIndirectlyWithSpecializationConstants) {
  std::string why;
  auto ctx = testing::try_create<Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const uint32_t n = 1000, groups = 3;
  Buffer in(*ctx, n * sizeof(float));
  Buffer out(*ctx, n * sizeof(float));
  Buffer args(*ctx, 3 * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  std::vector<float> x(n, 2.0f);
  in.upload<float>(x);
  auto y = out.as<float>();
  std::fill(y.begin(), y.end(), -1.0f);
  const uint32_t count[] = {groups, 1, 1};
  args.upload<uint32_t>(count);
  struct { float a, b; uint32_t count; } params{3.0f, 0.0f, n};
  const int32_t offset[] = {40};
  ComputePipeline pipeline(*ctx, "scale_buffer.comp", 2, sizeof(params), 0, offset);
  ctx->run_commands([&](VkCommandBuffer cmd) {
    const Buffer* buffers[] = {&in, &out};
    pipeline.dispatch_indirect(cmd, buffers, &params, args, 0);
    compute_to_compute_barrier(cmd);
  });
  for (uint32_t i = 0; i < n; ++i) ASSERT_EQ(y[i], i < 64 * groups ? 46.0f : -1.0f) << "element " << i;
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

TEST(TexelView, MoreTexelsThanTheDeviceReadsIsAClearError) {
  std::string why;
  auto ctx = testing::try_create<Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  const VkDeviceSize limit = ctx->limits().maxTexelBufferElements;
  Buffer fits(*ctx, 4 * 1024, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
  EXPECT_NE(TexelView(*ctx, fits, VK_FORMAT_R32_UINT).handle(), VkBufferView{VK_NULL_HANDLE});
  // One texel more than the limit (the memory is reserved, never touched).
  Buffer over(*ctx, 4 * (limit + 1), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
  try {
    TexelView view(*ctx, over, VK_FORMAT_R32_UINT);
    FAIL() << "a view past maxTexelBufferElements was made";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(limit + 1) + " texels"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(limit)), std::string::npos) << e.what();
  }
}

}  // namespace speechface::vk
