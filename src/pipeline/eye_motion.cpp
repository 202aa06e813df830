#include "pipeline/eye_motion.h"

#include <algorithm>
#include <cmath>

#include "core/seeded_random.h"
#include "pipeline/motion_curves.h"

namespace speechface::pipeline {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Gaze while speaking: fixations of 0.4 s plus an exponential of mean 1.1 s (mean 1.5 s),
// on targets within +-5 deg horizontally and +-2.5 deg vertically of the listener (small
// shifts, not gaze aversion); a saccade of amplitude A deg lasts 21 + 2.2 A ms (the main
// sequence, Carpenter 1988).
constexpr double kMinFixation = 0.4, kMeanExtraFixation = 1.1;
constexpr double kGazeYawRange = 5.0, kGazePitchRange = 2.5;

using Random = SeededRandom;

// The lid (0 open .. 1 shut) at time t of a blink whose shut phase starts at `shut`.
double blink_lid(double t, double shut) {
  const double d = t - shut;
  if (d <= -kBlinkClosing || d >= kBlinkShut + kBlinkOpening) return 0.0;
  if (d < 0.0) return ease_in_out((d + kBlinkClosing) / kBlinkClosing);
  if (d <= kBlinkShut) return 1.0;
  return 1.0 - ease_in_out((d - kBlinkShut) / kBlinkOpening);
}

struct Fixation {
  double start = 0;          // the saccade to it begins
  double yaw = 0, pitch = 0;  // degrees
};

std::vector<Fixation> fixations(double duration_s, std::uint64_t seed) {
  Random random(seed ^ 0x9e3779b97f4a7c15ULL);  // its own stream: blink settings leave the gaze alone
  std::vector<Fixation> out = {{0.0, 0.0, 0.0}};  // starts on the listener
  for (double t = kMinFixation + random.exponential(kMeanExtraFixation); t < duration_s;
       t += kMinFixation + random.exponential(kMeanExtraFixation)) {
    const double yaw = random.symmetric(kGazeYawRange);
    const double pitch = random.symmetric(kGazePitchRange);
    out.push_back({t, yaw, pitch});
  }
  return out;
}

}  // namespace

std::vector<double> blink_times(double duration_s, double fps, const EyeMotionOptions& options) {
  std::vector<double> out;
  if (!options.enabled || !(duration_s > 0.0) || !(fps > 0.0) || !(options.blinks_per_minute > 0.0)) return out;
  Random random(options.seed);
  const double mean = 60.0 / options.blinks_per_minute;
  // Inter-blink intervals are right-skewed (many short, a few long): a gamma of shape 2,
  // redrawn until it falls inside the bounds that keep the eyes from staring.
  auto interval = [&] {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double x = 0.5 * mean * (random.exponential(1.0) + random.exponential(1.0));
      if (x >= kMinBlinkInterval && x <= kMaxBlinkInterval) return x;
    }
    return std::clamp(mean, kMinBlinkInterval, kMaxBlinkInterval);
  };
  // The first blink falls anywhere in a first interval, after the lid has time to close.
  for (double t = kBlinkClosing + random.uniform() * interval(); t < duration_s; t += interval()) {
    const double shut = std::max(std::round(t * fps) / fps, kBlinkClosing);
    if (out.empty() || shut > out.back()) out.push_back(shut);
  }
  return out;
}

void add_eye_motion(scene::Animation& animation, const EyeMotionOptions& options) {
  if (!options.enabled) return;
  const double duration = animation.duration();
  const std::vector<double> blinks = blink_times(duration, animation.fps, options);
  const std::vector<Fixation> gaze = fixations(duration, options.seed);
  size_t next_blink = 0, fixation = 0;
  for (size_t n = 0; n < animation.frames.size(); ++n) {
    const double t = static_cast<double>(n) / animation.fps;
    while (next_blink < blinks.size() && blinks[next_blink] + kBlinkShut + kBlinkOpening <= t) ++next_blink;
    double blink = 0.0;
    for (size_t b = next_blink; b < blinks.size() && blinks[b] - kBlinkClosing < t; ++b)
      blink = std::max(blink, blink_lid(t, blinks[b]));
    while (fixation + 1 < gaze.size() && gaze[fixation + 1].start <= t) ++fixation;
    double yaw = gaze[fixation].yaw, pitch = gaze[fixation].pitch;
    if (fixation > 0) {  // still in the saccade to this fixation?
      const Fixation& from = gaze[fixation - 1];
      const double amplitude = std::hypot(yaw - from.yaw, pitch - from.pitch);
      const double s = ease_in_out((t - gaze[fixation].start) / (0.021 + 0.0022 * amplitude));
      yaw = from.yaw + s * (yaw - from.yaw);
      pitch = from.pitch + s * (pitch - from.pitch);
    }
    const double follow = std::clamp(-pitch / kLidTravelDegrees, 0.0, 1.0);
    const float lid = static_cast<float>(follow + (1.0 - follow) * blink);
    scene::EyeState& eyes = animation.frames[n].eyes;
    eyes.blink_left = eyes.blink_right = lid;
    eyes.gaze_yaw_radians = static_cast<float>(yaw * kPi / 180.0);
    eyes.gaze_pitch_radians = static_cast<float>(pitch * kPi / 180.0);
  }
  animation.has_eyes = true;
}

}  // namespace speechface::pipeline
