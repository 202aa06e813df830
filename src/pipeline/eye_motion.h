// Life beyond the mouth: blinks, small gaze shifts and upper lids that follow the gaze,
// added to an animation's eye channels (scene::EyeState). Seeded and deterministic: the
// same seed and length give the same eyes, on every platform (own random numbers, not the
// standard library's distributions, whose algorithms differ between libraries).
// Rates and durations come from the literature; docs/animation-format.md cites them.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/animation.h"

namespace speechface::pipeline {

struct EyeMotionOptions {
  bool enabled = true;
  std::uint64_t seed = 1;
  double blinks_per_minute = 20.0;  // conversation: 17 at rest .. 26 speaking (Bentivoglio et al. 1997)
};

// Every interval between blink starts lies in [kMinBlinkInterval, kMaxBlinkInterval] s, so
// the eyes close at least once every 6 s however the draw falls.
inline constexpr double kMinBlinkInterval = 0.8, kMaxBlinkInterval = 5.5;
// One blink: the lid falls in kBlinkClosing s, stays shut kBlinkShut s, rises in kBlinkOpening s
// (the up phase slower than the down phase: Evinger, Manning & Sibony 1991).
inline constexpr double kBlinkClosing = 0.08, kBlinkShut = 0.02, kBlinkOpening = 0.16;

// The upper lid follows vertical gaze about one to one (Becker & Fuchs 1988); from its rest
// height to shut it travels about 50 deg of the eyeball's arc, so looking down by p deg
// lowers it by p / kLidTravelDegrees of a blink. Looking up leaves it at rest (the rig has no
// raise shape).
inline constexpr double kLidTravelDegrees = 50.0;

// The moments the lids are fully shut, seconds from the start, for `duration_s` of animation
// at `fps` (each snapped to a frame time, so every blink has one frame with the eyes shut).
std::vector<double> blink_times(double duration_s, double fps, const EyeMotionOptions& options);

// Sets every frame's eyes (has_eyes = true); does nothing when !options.enabled.
void add_eye_motion(scene::Animation& animation, const EyeMotionOptions& options);

}  // namespace speechface::pipeline
