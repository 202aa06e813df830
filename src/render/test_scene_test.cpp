#include "render/test_scene.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <memory>
#include <vector>

#include "core/version.h"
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

// `render --test-scene`: the frames, their metadata (read back by OpenImageIO), and
// --resume keeping a frame already there.
TEST(TestScene, FramesAreWrittenWithTheirMetadataAndResumeKeepsThem) {
  std::string why;
  SPEECHFACE_REQUIRE(testing::try_create<vk::Context>(&why), "no Vulkan device: " << why);
  testing::TempDir dir;
  const std::filesystem::path out = dir.path() / "frames";
  std::vector<std::filesystem::path> written;
  render_test_scene_frames(out, 32, 24, 2, false, [&](const std::filesystem::path& p) { written.push_back(p); });
  ASSERT_EQ(written, (std::vector<std::filesystem::path>{out / "frame_0000.exr", out / "frame_0001.exr"}));
  auto in = OIIO::ImageInput::open((out / "frame_0001.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 32);
  EXPECT_EQ(spec.height, 24);
  EXPECT_EQ(spec.nchannels, 5);
  EXPECT_EQ(spec.get_string_attribute("speechface:version"), kVersion);
  EXPECT_EQ(spec.get_string_attribute("speechface:frame"), "1");
  EXPECT_EQ(spec.get_string_attribute("speechface:scene"), "builtin:test");
  EXPECT_FALSE(spec.get_string_attribute("vulkan:device").empty());
  in->close();

  std::filesystem::remove(out / "frame_0001.exr");
  const auto kept = std::filesystem::last_write_time(out / "frame_0000.exr");
  written.clear();
  render_test_scene_frames(out, 32, 24, 3, true, [&](const std::filesystem::path& p) { written.push_back(p); });
  EXPECT_EQ(written, (std::vector<std::filesystem::path>{out / "frame_0001.exr", out / "frame_0002.exr"}));
  EXPECT_EQ(std::filesystem::last_write_time(out / "frame_0000.exr"), kept);
}

}  // namespace speechface::render
