#include "render/textures.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace speechface::render
