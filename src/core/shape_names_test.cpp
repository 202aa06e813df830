#include "core/shape_names.h"

#include <gtest/gtest.h>

#include <set>

namespace speechface {
namespace {

TEST(ShapeNames, ArkitHasItsFiftyTwoInLiveLinkOrder) {
  const auto& names = arkit_shape_names();
  ASSERT_EQ(names.size(), 52u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), 52u);
  // Live Link Face's columns: index 17 is JawOpen, 21 MouthLeft, 51 TongueOut.
  EXPECT_EQ(names[0], "eyeBlinkLeft");
  EXPECT_EQ(names[17], "jawOpen");
  EXPECT_EQ(names[21], "mouthLeft");
  EXPECT_EQ(names[43], "browInnerUp");
  EXPECT_EQ(names[51], "tongueOut");
  EXPECT_EQ(oculus_viseme_names().size(), 15u);
}

TEST(ShapeNames, EverySpellingRigsUseMapsToTheCanonicalName) {
  EXPECT_EQ(canonical_shape_name("eyeBlinkLeft"), "eyeBlinkLeft");
  EXPECT_EQ(canonical_shape_name("eyeBlink_L"), "eyeBlinkLeft");
  EXPECT_EQ(canonical_shape_name("EyeBlinkLeft"), "eyeBlinkLeft");
  EXPECT_EQ(canonical_shape_name("shapes.mouthSmile_R"), "mouthSmileRight");
  EXPECT_EQ(canonical_shape_name("Face|jawOpen"), "jawOpen");
  EXPECT_EQ(canonical_shape_name("viseme_PP"), "viseme_PP");
  EXPECT_EQ(canonical_shape_name("viseme_aa"), "viseme_aa");
  EXPECT_FALSE(canonical_shape_name("smile"));
  EXPECT_FALSE(canonical_shape_name("jawOpen2"));
  EXPECT_FALSE(canonical_shape_name(""));
}

TEST(ShapeNames, MirroredNamesSwapTheSide) {
  EXPECT_EQ(mirrored_shape_name("mouthSmileLeft"), "mouthSmileRight");
  EXPECT_EQ(mirrored_shape_name("eyeLookInRight"), "eyeLookInLeft");
  EXPECT_FALSE(mirrored_shape_name("jawOpen"));
  for (const std::string& n : arkit_shape_names())
    if (auto m = mirrored_shape_name(n)) {
      EXPECT_TRUE(canonical_shape_name(*m)) << n;
    }
}

}  // namespace
}  // namespace speechface
