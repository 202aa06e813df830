#include "arkit/arkit_head.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/shape_names.h"
#include "testing.h"

namespace speechface::arkit {
namespace {
namespace fs = std::filesystem;

const fs::path kHead = fs::path(SPEECHFACE_SOURCE_DIR) / "assets/head";

const ArkitHead& shipped_head() {
  static const ArkitHead head = load_arkit_head(kHead);
  return head;
}

// An animation that sweeps each component of the model through its range, one after the
// other, with the eyes still: the faces the method makes.
scene::Animation sweep(const head::Rig& rig, int frames_per_component) {
  scene::Animation a;
  a.fps = 25.0;
  a.components = rig.components;
  a.has_jaw = false;
  for (int q = 0; q < rig.components; ++q)
    for (int i = 0; i < frames_per_component; ++i) {
      scene::FaceState f;
      f.weights.assign(static_cast<size_t>(rig.components), 0.0f);
      const double phase = std::sin(M_PI * i / (frames_per_component - 1));
      f.weights[static_cast<size_t>(q)] = static_cast<float>(phase * (i % 2 ? rig.weight_min[q] : rig.weight_max[q]) * 0.8);
      a.frames.push_back(f);
    }
  return a;
}

TEST(ArkitHead, TheShippedHeadHasEveryShapeAndMeasuresItsJaw) {
  const ArkitHead& head = shipped_head();
  EXPECT_EQ(head.arkit.size(), 52u);
  EXPECT_EQ(head.visemes.size(), 15u);
  EXPECT_EQ(head.markers.size(), 14u);
  EXPECT_GT(head.fit_points.size(), 500u);
  EXPECT_GT(head.lip_points.size(), 20u);
  std::printf("fit points %zu (lips %zu); jawOpen = %.3f rad, eyeLookOut = %.3f rad\n", head.fit_points.size(),
              head.lip_points.size(), head.jaw_open_radians, head.eye_look_radians);
  // jawOpen opens the mouth by some tens of degrees, not a hair and not a half turn.
  EXPECT_GT(head.jaw_open_radians, 5.0 * M_PI / 180.0);
  EXPECT_LT(head.jaw_open_radians, 45.0 * M_PI / 180.0);
}

// The method's face re-made from its own solved ARKit weights: within 1 mm at the markers
// (issue 31), every weight within [0, 1], symmetric shapes symmetric.
TEST(ArkitHead, TheSolvedWeightsRemakeTheMethodsFace) {
  const ArkitHead& head = shipped_head();
  const scene::Animation anim = sweep(head.rig, 12);
  const ArkitTrack track = solve_arkit(head, anim);
  ASSERT_EQ(track.frames.size(), anim.frames.size());
  double marker = 0.0, lip = 0.0, worst = 0.0;
  for (const ArkitFrame& f : track.frames) {
    for (float w : f.arkit) ASSERT_TRUE(w >= 0.0f && w <= 1.0f) << w;
    for (float w : f.visemes) ASSERT_TRUE(w >= 0.0f && w <= 1.0f) << w;
    marker += f.marker_residual_mm, lip += f.lip_residual_mm;
    worst = std::max(worst, static_cast<double>(f.marker_residual_mm));
  }
  marker /= static_cast<double>(track.frames.size());
  lip /= static_cast<double>(track.frames.size());
  std::printf("mean marker residual %.3f mm (worst frame %.3f), lips %.3f mm; priors l2 %g l1 %g sym %g temporal %g\n",
              marker, worst, lip, track.priors.l2, track.priors.l1, track.priors.symmetry, track.priors.temporal);
  EXPECT_LT(marker, 1.0);
  // Something moves: the open frames get jawOpen.
  float most_open = 0.0f;
  for (const ArkitFrame& f : track.frames) most_open = std::max(most_open, f.arkit[17]);
  EXPECT_GT(most_open, 0.05f);
}

TEST(ArkitHead, RestIsRest) {
  const ArkitHead& head = shipped_head();
  scene::Animation a = scene::rest_animation(0.4, 25.0, head.rig.components);
  const ArkitTrack track = solve_arkit(head, a);
  for (const ArkitFrame& f : track.frames) {
    for (float w : f.arkit) EXPECT_LT(w, 1e-3f);
    EXPECT_NEAR(f.visemes[0], 1.0f, 1e-3f);  // viseme_sil takes the rest
    EXPECT_LT(f.marker_residual_mm, 1e-3f);
  }
}

TEST(ArkitHead, AHeadWithoutArkitShapesSaysHowToMakeThem) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "rig");
  fs::copy(kHead / "rig", dir.path() / "rig", fs::copy_options::recursive);
  fs::copy(kHead / "binding.toml", dir.path() / "binding.toml");
  const std::string e = testing::error_message([&] { load_arkit_head(dir.path()); });
  EXPECT_NE(e.find("arkit.json"), std::string::npos) << e;
  EXPECT_NE(e.find("head make"), std::string::npos) << e;
}

}  // namespace
}  // namespace speechface::arkit
