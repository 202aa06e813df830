// Issue 31's measures of a user's character (the shipped Face Cap head) speaking make demo's
// sentence, through the product's own parts: animate (pipeline/), the ARKit solve (arkit/),
// the character as the renderer reads it (character/).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "arkit/arkit_head.h"
#include "arkit/arkit_track.h"
#include "character/character.h"
#include "core/error.h"
#include "core/shape_names.h"
#include "head/head_geometry.h"
#include "pipeline/animate.h"
#include "pipeline/model_folder.h"
#include "pipeline/script.h"
#include "scene/animation.h"
#include "testing.h"

namespace speechface {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;

// Issue 31's measures on the demo sentence (make demo's speech and script, the shipped model
// and head) for the Face Cap character as the renderer reads it (character/): its lip opening
// (its lip middles found from its mouthClose shape) against the method's (the lip markers),
// its chin against the synthesised jaw angle, and its lips closing on the bilabials.
TEST(Character, FaceCapSpeaksTheDemoSentenceWithTheMethodsLipsAndJaw) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  testing::TempDir dir;
  const std::string sentence =
      "Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips.";
  const fs::path wav = dir.path() / "speech.wav";
  ASSERT_EQ(std::system(("espeak-ng -v en-us -s 140 -w '" + wav.string() + "' '" + sentence + "'").c_str()), 0);
  pipeline::AnimateOptions options;
  options.script_phones = pipeline::phones_of_text(sentence, "en", pipeline::kDefaultWordPauses);
  options.script_words = pipeline::script_words(sentence);
  const pipeline::AnimationResult result = pipeline::animate_file(wav, pipeline::load_model(kSource / "assets/model"), options);
  const scene::Animation& anim = result.animation;
  const arkit::ArkitHead head = arkit::load_arkit_head(kSource / "assets/head");
  const character::Character c = character::read_character(kSource / "assets/characters/facecap/FaceCapHeadGeneric.fbx");
  // Solved for Face Cap, as a scene with it does (production/scene_job.cpp).
  const arkit::ArkitTrack track = arkit::solve_arkit(head, anim, &c.rig);
  const scene::Animation shaped = arkit::with_shapes(anim, track);

  auto shape = [&](const std::string& canonical) -> const head::Shape& {
    for (const head::Shape& s : c.rig.shapes)
      if (canonical_shape_name(s.name).value_or("") == canonical) return s;
    throw Error("no " + canonical);
  };
  const auto [upper, lower] = head::lip_middles(shape("mouthClose"));
  // The chin: the lowest of the vertices jawOpen moves by at least half its largest move (the
  // one it moves most is on the lower lip, which mouthClose moves too).
  const int chin = [&] {
    const head::Shape& jaw = shape("jawOpen");
    float most = 0.0f;
    for (const Eigen::Vector3f& d : jaw.deltas) most = std::max(most, d.norm());
    int best = -1;
    for (size_t k = 0; k < jaw.vertices.size(); ++k)
      if (jaw.deltas[k].norm() >= 0.5f * most &&
          (best < 0 || c.rig.cage.positions[static_cast<size_t>(jaw.vertices[k])].y() < c.rig.cage.positions[static_cast<size_t>(best)].y()))
        best = jaw.vertices[k];
    return best;
  }();
  auto posed = [&](const scene::FaceState& f, int v) {
    Eigen::Vector3f p = c.rig.cage.positions[static_cast<size_t>(v)];
    for (const head::Shape& s : c.rig.shapes) {
      const float w = scene::shape_share(f, s.name);
      for (size_t k = 0; k < s.vertices.size(); ++k)
        if (s.vertices[k] == v) p += w * s.deltas[k];
    }
    return p;
  };
  std::vector<double> method_gap, rig_gap, method_jaw, rig_chin;
  for (size_t t = 0; t < anim.frames.size(); ++t) {
    const std::vector<Eigen::Vector3f> p = arkit::method_face(head.rig, anim.frames[t], anim.has_jaw);
    method_gap.push_back((arkit::marker_position(head.markers[0], p) - arkit::marker_position(head.markers[1], p)).norm());
    rig_gap.push_back((posed(shaped.frames[t], upper) - posed(shaped.frames[t], lower)).norm());
    method_jaw.push_back(anim.has_jaw ? anim.frames[t].jaw_radians
                                      : head::jaw_radians_from_weights(head.rig.jaw.degrees_per_weight, anim.frames[t].weights));
    rig_chin.push_back(-posed(shaped.frames[t], chin).y());
  }
  // Bilabials: every run of P, B or M in the 100 Hz track, at the video frame nearest its
  // middle; the lips close there if, within a frame of it, the gap falls within 10 % of the
  // closed gap (the character's at rest: its mesh is modelled with the lips together).
  const double rig_closed_gap = (c.rig.cage.positions[static_cast<size_t>(upper)] - c.rig.cage.positions[static_cast<size_t>(lower)]).norm();
  const double method_rest_gap = (arkit::marker_position(head.markers[0], head.rig.cage.positions) -
                                  arkit::marker_position(head.markers[1], head.rig.cage.positions)).norm();
  int closures = 0, met = 0, method_closed = 0;
  const std::vector<face::FrameDebug>& track100 = result.synthesis.track;
  for (size_t i = 0; i < track100.size();) {
    const std::string& p = track100[i].phone;
    size_t j = i;
    while (j < track100.size() && track100[j].phone == p) ++j;
    if (p == "P" || p == "B" || p == "M") {
      const double middle_s = 0.5 * (static_cast<double>(i) + static_cast<double>(j)) / result.frame_rate;
      const long f = std::lround(middle_s * anim.fps);
      double gap = 1e30;
      for (long k = std::max(0L, f - 1); k <= std::min<long>(f + 1, static_cast<long>(rig_gap.size()) - 1); ++k)
        gap = std::min(gap, rig_gap[static_cast<size_t>(k)]);
      ++closures;
      met += gap <= 1.1 * rig_closed_gap ? 1 : 0;
      double mgap = 1e30;
      for (long k = std::max(0L, f - 1); k <= std::min<long>(f + 1, static_cast<long>(rig_gap.size()) - 1); ++k)
        mgap = std::min(mgap, method_gap[static_cast<size_t>(k)]);
      method_closed += mgap <= method_rest_gap ? 1 : 0;
      std::printf("  %s at %.2f s: Face Cap's lip gap %.2f mm (closed %.2f), the method's lip markers %.2f mm (rest %.2f)\n",
                  p.c_str(), middle_s, gap, rig_closed_gap, mgap, method_rest_gap);
    }
    i = j;
  }
  const double lips_r = testing::pearson(method_gap, rig_gap), jaw_r = testing::pearson(method_jaw, rig_chin);
  const arkit::TrackFit fit = arkit::track_fit(track);
  std::printf("the default head re-made from its ARKit weights: markers %.3f mm, lips %.3f mm from the method's face\n",
              fit.marker_mean_mm, fit.lip_mean_mm);
  std::printf("Face Cap on the demo sentence (%zu frames): lip opening r = %.3f, jaw r = %.3f, closed on %d of the "
              "sentence's %d bilabials\n",
              anim.frames.size(), lips_r, jaw_r, met, closures);
  EXPECT_GE(jaw_r, 0.9);
  EXPECT_GE(lips_r, 0.9);
  // The method's own lips close on every bilabial (the model's lip closure, face/lip_closure.h:
  // without it "Map" at 2.75 s stayed 0.73 mm open).
  EXPECT_GT(closures, 3);
  EXPECT_EQ(method_closed, closures);
  // And Face Cap's on every one (issue 31): solved for Face Cap, whose mouthRollUpper parts
  // its lips where the default head's does not (6 of 7 before: the P at 5.13 s, 4.39 mm).
  EXPECT_EQ(met, closures);
}

}  // namespace
}  // namespace speechface
