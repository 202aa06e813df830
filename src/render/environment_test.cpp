#include "render/environment.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace speechface::render {

static Image latlong(int w, int h, float (*radiance)(float theta)) {
  Image img{w, h, {"R", "G", "B"}, {}};
  for (int y = 0; y < h; ++y) {
    const float theta = 3.14159265f * (static_cast<float>(y) + 0.5f) / static_cast<float>(h);
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) img.pixels.push_back(radiance(theta));
  }
  return img;
}

TEST(Environment, AUniformSkyGivesPiTimesItsRadiance) {
  const ShCoefficients sh = project_environment(latlong(128, 64, [](float) { return 0.5f; }));
  for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1)})
    EXPECT_NEAR(sh_irradiance(sh, n).r, 0.5f * 3.14159265f, 0.01f);
}

TEST(Environment, ASkyAboveLightsUpFacingNormalsMore) {
  // Radiance 1 in the upper hemisphere, 0 below: E(up) = pi, E(down) = 0, E(side) = pi/2.
  const ShCoefficients sh = project_environment(latlong(128, 64, [](float t) { return t < 1.5707963f ? 1.0f : 0.0f; }));
  EXPECT_NEAR(sh_irradiance(sh, {0, 1, 0}).g, 3.14159f, 0.25f);   // SH9 rings a little
  EXPECT_NEAR(sh_irradiance(sh, {0, -1, 0}).g, 0.0f, 0.25f);
  EXPECT_NEAR(sh_irradiance(sh, {1, 0, 0}).g, 1.5708f, 0.1f);
}

TEST(Environment, NeedsColourChannels) {
  Image grey{2, 1, {"Y"}, {1, 1}};
  EXPECT_THROW(project_environment(grey), Error);
}

}  // namespace speechface::render
