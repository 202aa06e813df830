#include "render/aov_layout.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace speechface::render {

TEST(AovLayout, GroupsLandInTheSceneOrder) {
  const AovLayout l = aov_layout({"id", "beauty", "motion"});
  EXPECT_EQ(l.channels, (std::vector<std::string>{"id", "R", "G", "B", "A", "motion.X", "motion.Y"}));
  EXPECT_EQ(l.offset[static_cast<size_t>(Aov::id)], 0);
  EXPECT_EQ(l.offset[static_cast<size_t>(Aov::beauty)], 1);
  EXPECT_EQ(l.offset[static_cast<size_t>(Aov::motion)], 5);
  EXPECT_EQ(l.count[static_cast<size_t>(Aov::beauty)], 4);
  EXPECT_FALSE(l.has(Aov::depth));
  EXPECT_EQ(l.floats_per_pixel, 7);
  EXPECT_EQ(aov_layout({"cryptomatte"}).channels.size(), 24u);  // 2 layers x 3 x RGBA
}

TEST(AovLayout, UnknownRepeatedOrNoAovsAreRefused) {
  EXPECT_THROW(aov_layout({"specular"}), Error);
  EXPECT_THROW(aov_layout({"Z", "Z"}), Error);
  EXPECT_THROW(aov_layout({}), Error);
}

TEST(AovLayout, BlenderNamesLiveInTheViewLayer) {
  EXPECT_EQ(channel_name("N.Y", "speechface"), "N.Y");
  EXPECT_EQ(channel_name("A", "blender"), "ViewLayer.Combined.A");
  EXPECT_EQ(channel_name("id", "blender"), "ViewLayer.IndexOB.X");
  EXPECT_EQ(channel_name("albedo.G", "blender"), "ViewLayer.DiffCol.G");
  EXPECT_EQ(channel_name("CryptoMaterial02.B", "blender"), "ViewLayer.CryptoMaterial02.B");
  EXPECT_THROW(channel_name("R", "nuke"), Error);
}

}  // namespace speechface::render
