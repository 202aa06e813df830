#include "render/framing.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "head/head_loader.h"
#include "scene/materials.h"

namespace speechface::render {
namespace {

glm::vec3 to_ndc(const scene::Camera& c, int width, int height, glm::vec3 p) {
  const glm::mat4 m = glm::perspectiveRH_ZO(glm::radians(c.fov_y_degrees), static_cast<float>(width) / static_cast<float>(height),
                                            c.near_clip, c.far_clip) *
                      glm::lookAtRH(c.position, c.target, c.up);
  const glm::vec4 q = m * glm::vec4(p, 1.0f);
  return glm::vec3(q) / q.w;
}

// The shipped head (MakeHuman, assets/head), framed for 1280x720 and for a portrait
// 720x1280: every control vertex in frame, inside the 5 % margin, the eyes a third from
// the top (NDC y = +1/3, within the perspective of their depth behind the nose).
TEST(Framing, TheShippedHeadIsFramedAsAPortrait) {
  const head::HeadGeometry head =
      head::load_head(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig/rig.json", 0);
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{720, 1280}, std::pair{200, 150}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const scene::Camera c = portrait_camera(head, w, h);
    float top = -2, bottom = 2, widest = 0;
    for (const glm::vec3& p : head.base) {
      const glm::vec3 n = to_ndc(c, w, h, p);
      top = std::max(top, n.y);
      bottom = std::min(bottom, n.y);
      widest = std::max(widest, std::abs(n.x));
      ASSERT_GT(n.z, 0.0f);
      ASSERT_LT(n.z, 1.0f);
    }
    EXPECT_LE(top, 0.96f);
    EXPECT_GE(bottom, -0.96f);
    EXPECT_LE(widest, 0.96f);
    EXPECT_GT(std::max(top, -bottom), 0.7f) << "the head fills the frame rather than floating in it";
    int eyes = 0;
    for (size_t i = 0; i < head.objects.size(); ++i)
      if (scene::material_key(head.objects[i]) == "eyes") {
        ++eyes;
        // NDC y = +1 is the top: a third from the top is +1/3.
        EXPECT_NEAR(to_ndc(c, w, h, head.object_centre[i]).y, 1.0f / 3.0f, 0.04f) << head.objects[i];
      }
    EXPECT_EQ(eyes, 2);
  }
}

TEST(Framing, AHeadWithoutEyesPutsTheLineAtSixtyPercent) {
  head::HeadGeometry head;
  head.base = {{-50, 0, -50}, {50, 200, 50}};
  const scene::Camera c = portrait_camera(head, 400, 400);
  EXPECT_NEAR(to_ndc(c, 400, 400, {0, 120, 50}).y, 1.0f / 3.0f, 1e-3f);
  EXPECT_THROW(portrait_camera(head::HeadGeometry{}, 400, 400), Error);
}

}  // namespace
}  // namespace speechface::render
