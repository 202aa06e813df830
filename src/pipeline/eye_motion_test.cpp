#include "pipeline/eye_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace speechface::pipeline {
namespace {

scene::Animation still(double seconds, double fps) { return scene::rest_animation(seconds, fps, 1); }

// Issue 15's Done-when, on two minutes at the demo's 25 fps and at 24 and 60 fps, several
// seeds: the eyes shut (a frame at 1) at least once every 6 s, counting from the start and
// to the end, and each blink is fully open again within 300 ms of starting to close.
TEST(EyeMotion, TheEyesCloseEverySixSecondsAndReopenWithin300Ms) {
  for (double fps : {24.0, 25.0, 60.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u, 77u}) {
      EyeMotionOptions options;
      options.seed = seed;
      scene::Animation a = still(120.0, fps);
      add_eye_motion(a, options);
      ASSERT_TRUE(a.has_eyes);
      // The lid beyond what the gaze asks of it (lids follow a downward gaze).
      auto blink_part = [&](size_t n) {
        const double pitch_deg = -a.frames[n].eyes.gaze_pitch_radians * 180.0 / 3.14159265358979;
        const double follow = std::clamp(pitch_deg / kLidTravelDegrees, 0.0, 1.0);
        return (a.frames[n].eyes.blink_left - follow) / (1.0 - follow);
      };
      double last_shut = 0.0;
      int blinks = 0;
      for (size_t n = 0; n < a.frames.size(); ++n) {
        EXPECT_EQ(a.frames[n].eyes.blink_left, a.frames[n].eyes.blink_right);
        if (a.frames[n].eyes.blink_left < 0.999f) continue;
        const double t = static_cast<double>(n) / fps;
        EXPECT_LE(t - last_shut, 6.0) << "fps " << fps << " seed " << seed << ": no blink before " << t << " s";
        if (n == 0 || a.frames[n - 1].eyes.blink_left < 0.999f) ++blinks;
        last_shut = t;
        // Open again (< 2 % of a blink) within 300 ms of the lid starting to fall.
        const size_t open_by = n + static_cast<size_t>(std::floor((0.3 - kBlinkClosing) * fps));
        if (open_by < a.frames.size()) {
          EXPECT_LT(blink_part(open_by), 0.02) << "fps " << fps << " at " << t;
        }
      }
      EXPECT_LE(120.0 - last_shut, 6.0);
      // 15-26 a minute is what people do (Bentivoglio et al. 1997).
      EXPECT_GE(blinks, 2 * 15) << "fps " << fps << " seed " << seed;
      EXPECT_LE(blinks, 2 * 26) << "fps " << fps << " seed " << seed;
    }
  }
}

TEST(EyeMotion, TheSameSeedGivesTheSameEyesAndAnotherSeedOthers) {
  scene::Animation a = still(30.0, 25.0), b = still(30.0, 25.0), c = still(30.0, 25.0);
  EyeMotionOptions one, other;
  other.seed = 2;
  add_eye_motion(a, one);
  add_eye_motion(b, one);
  add_eye_motion(c, other);
  bool differs = false;
  for (size_t n = 0; n < a.frames.size(); ++n) {
    EXPECT_EQ(a.frames[n].eyes.blink_left, b.frames[n].eyes.blink_left);
    EXPECT_EQ(a.frames[n].eyes.gaze_yaw_radians, b.frames[n].eyes.gaze_yaw_radians);
    differs |= a.frames[n].eyes.blink_left != c.frames[n].eyes.blink_left;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(blink_times(30.0, 25.0, one), blink_times(30.0, 25.0, one));
}

// Small shifts around the listener: within 5 deg across and 2.5 deg up or down, a few a
// second at most, and a lid that lowers with a downward gaze.
TEST(EyeMotion, GazeShiftsAreSmallAndTheLidsFollowThem) {
  scene::Animation a = still(60.0, 25.0);
  add_eye_motion(a, {});
  int shifts = 0;
  bool followed = false;
  for (size_t n = 0; n < a.frames.size(); ++n) {
    const scene::EyeState& e = a.frames[n].eyes;
    EXPECT_LE(std::abs(e.gaze_yaw_radians), 5.0 * 3.14159265 / 180.0 + 1e-6);
    EXPECT_LE(std::abs(e.gaze_pitch_radians), 2.5 * 3.14159265 / 180.0 + 1e-6);
    if (n > 0 && e.gaze_yaw_radians != a.frames[n - 1].eyes.gaze_yaw_radians &&
        a.frames[n - 1].eyes.gaze_yaw_radians == a.frames[n > 1 ? n - 2 : 0].eyes.gaze_yaw_radians)
      ++shifts;
    if (e.gaze_pitch_radians < -0.02f && e.blink_left > 0.0f && e.blink_left < 0.5f) followed = true;
  }
  EXPECT_GE(shifts, 20);  // a fixation lasts 1.5 s on average
  EXPECT_LE(shifts, 60);
  EXPECT_TRUE(followed);
}

TEST(EyeMotion, SwitchedOffLeavesTheEyesAlone) {
  scene::Animation a = still(10.0, 25.0);
  EyeMotionOptions off;
  off.enabled = false;
  add_eye_motion(a, off);
  EXPECT_FALSE(a.has_eyes);
  for (const scene::FaceState& f : a.frames) EXPECT_EQ(f.eyes.blink_left, 0.0f);
  EXPECT_TRUE(blink_times(10.0, 25.0, off).empty());
}

}  // namespace
}  // namespace speechface::pipeline
