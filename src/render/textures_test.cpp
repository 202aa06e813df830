#include "render/textures.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "character/character.h"
#include "testing.h"

namespace speechface::render {
namespace {

head::ObjectTexture checker(int side, uint8_t a, uint8_t b) {
  head::ObjectTexture t;
  t.width = t.height = side;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const uint8_t v = (x + y) % 2 ? a : b;
      t.rgba.insert(t.rgba.end(), {v, v, v, 255});
    }
  return t;
}

// No texture: one white texel (the binding must hold an image) and no object textured.
TEST(Textures, WithoutTexturesOneWhiteTexel) {
  const TextureArrayTexels t = texture_array_texels({}, 3);
  EXPECT_EQ(t.levels.size(), 1u);
  EXPECT_EQ(t.levels[0][0], (std::vector<uint8_t>{255, 255, 255, 255}));
  EXPECT_EQ(t.object_layer, (std::vector<uint32_t>{0, 0, 0}));
}

// A full mip chain per layer; one atlas on several objects is one layer; a smaller texture is
// resized to the array's size; and a black-white checker averages to mid-grey in linear
// light (sRGB 188), not to sRGB 128, at the 1x1 level.
TEST(Textures, MipChainsSharedAtlasesAndLinearFiltering) {
  const head::ObjectTexture atlas = checker(16, 0, 255), small = checker(4, 255, 255);
  const TextureArrayTexels t = texture_array_texels({atlas, {}, atlas, small}, 4);
  EXPECT_EQ(t.width, 16u);
  EXPECT_EQ(t.mip_levels, 5u);  // 16, 8, 4, 2, 1
  EXPECT_EQ(t.object_layer, (std::vector<uint32_t>{1, 0, 1, 2}));
  ASSERT_EQ(t.levels.size(), 2u);
  for (const auto& layer : t.levels) {
    ASSERT_EQ(layer.size(), 5u);
    for (uint32_t m = 0; m < 5; ++m) EXPECT_EQ(layer[m].size(), 4u * (16u >> m) * (16u >> m));
  }
  EXPECT_NEAR(t.levels[0][4][0], 188, 3) << "the mean of 0 and 1 in linear light, sRGB-encoded";
  EXPECT_EQ(t.levels[1][0][0], 255) << "white stays white when resized";
}

// A drawn eye: grey skin, a white sclera disc, a dark-red iris, a black pupil.
head::ObjectTexture drawn_eye(int w, int h, float cx, float cy, float sclera, float iris, float pupil) {
  head::ObjectTexture t;
  t.width = w, t.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float r = std::hypot(static_cast<float>(x) + 0.5f - cx, static_cast<float>(y) + 0.5f - cy);
      std::array<uint8_t, 4> c = {150, 150, 150, 255};
      if (r < pupil) c = {8, 6, 6, 255};
      else if (r < iris) c = {110, 40, 30, 255};
      else if (r < sclera) c = {235, 230, 225, 255};
      t.rgba.insert(t.rgba.end(), c.begin(), c.end());
    }
  return t;
}

// The pupil's centre and both radii of a drawn eye, off the image's centre; none where there is
// no pupil (a checker) or no sclera around the dark disc.
TEST(IrisTexture, FindsTheDiscOfADrawnEye) {
  const std::optional<IrisDisc> d = find_iris(drawn_eye(320, 200, 201.0f, 90.0f, 80.0f, 36.0f, 12.0f));
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->x, 201.0f, 0.6f);
  EXPECT_NEAR(d->y, 90.0f, 0.6f);
  EXPECT_NEAR(d->pupil_radius, 12.0f, 0.6f);
  EXPECT_NEAR(d->iris_radius, 36.0f, 1.5f);
  EXPECT_FALSE(find_iris(checker(64, 255, 0)));
  EXPECT_FALSE(find_iris(drawn_eye(320, 200, 201.0f, 90.0f, 0.0f, 500.0f, 12.0f))) << "no lighter ring: a dark spot, not an eye";
}

// The cut square: the pupil at its centre, the iris's edge kIrisEdgeShare of the width out.
TEST(IrisTexture, CentredIrisPutsThePupilInTheMiddle) {
  const head::ObjectTexture eye = drawn_eye(320, 200, 201.0f, 90.0f, 80.0f, 36.0f, 12.0f);
  const head::ObjectTexture c = centred_iris(eye, *find_iris(eye));
  EXPECT_EQ(c.width, c.height);
  EXPECT_NEAR(static_cast<float>(c.width) * kIrisEdgeShare, 36.0f, 1.5f);
  auto red = [&](int x, int y) { return c.rgba[4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(c.width) + static_cast<std::size_t>(x))]; };
  const int mid = c.width / 2;
  EXPECT_LT(red(mid, mid), 20) << "the pupil";
  EXPECT_EQ(red(mid + static_cast<int>(0.2f * static_cast<float>(c.width)), mid), 110) << "the iris";
  EXPECT_GT(red(mid + static_cast<int>(0.3f * static_cast<float>(c.width)), mid), 200) << "the sclera";
}

// MakeHuman's own eye texture (two front views and a highlight disc on one image): one of its
// two irises, where the image shows them (pupils at about (295, 727) and (722, 305) of 1024,
// iris radii about 117 px, read off the image).
TEST(IrisTexture, FindsAnIrisOnMakeHumansEyeTexture) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const head::ObjectTexture t = character::read_texture(data / "makehuman" / "proxies" / "eyes-high-poly" / "brown_eye.png");
  const std::optional<IrisDisc> d = find_iris(t);
  ASSERT_TRUE(d);
  const bool lower_left = std::hypot(d->x - 295.0f, d->y - 727.0f) < 10.0f;
  const bool upper_right = std::hypot(d->x - 722.0f, d->y - 305.0f) < 10.0f;
  EXPECT_TRUE(lower_left || upper_right) << d->x << ", " << d->y;
  EXPECT_NEAR(d->iris_radius, 117.0f, 10.0f);
  // Its pupil: the dark core, inside the iris (the brown iris's inner fibres are near black too).
  EXPECT_GT(d->pupil_radius, 0.2f * d->iris_radius);
  EXPECT_LT(d->pupil_radius, 0.5f * d->iris_radius);
}

}  // namespace
}  // namespace speechface::render
