#include "render/test_scene.h"

#include <gtest/gtest.h>

#include <memory>

#include "testing.h"

namespace speechface::render {

TEST(TestScene, SphereIsLitAndDeterministic) {
  std::string why;
  std::unique_ptr<vk::Context> ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);

  const Image a = render_test_scene(*ctx, 64, 48);
  const Image b = render_test_scene(*ctx, 64, 48);
  ASSERT_EQ(a.pixels, b.pixels) << "same scene, same device: must be bit-identical";

  // The centre pixel sees the sphere: opaque, at depth ~3 (camera at z=4, radius 1).
  const int A = a.channel_index("A"), Z = a.channel_index("Z"), R = a.channel_index("R");
  EXPECT_EQ(a.at(32, 24, A), 1.0f);
  EXPECT_NEAR(a.at(32, 24, Z), 3.0f, 0.1f);
  // The top-left corner is background: transparent, no depth.
  EXPECT_EQ(a.at(0, 0, A), 0.0f);
  EXPECT_EQ(a.at(0, 0, Z), 0.0f);
  // The light comes from the upper left: that side of the sphere is brighter.
  EXPECT_GT(a.at(26, 20, R), a.at(38, 28, R));
}

}  // namespace speechface::render
