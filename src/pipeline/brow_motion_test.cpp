#include "pipeline/brow_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "audio/audio.h"
#include "testing.h"

namespace speechface::pipeline {
namespace {

// A voice at `base_hz` whose F0 rises by `accent_semitones` around each of `accents` (s) and
// falls back within 0.15 s either side: a vowel-like pulse train, loud throughout.
std::vector<float> intoned(double seconds, double base_hz, const std::vector<double>& accents, double accent_semitones) {
  std::vector<float> s(static_cast<std::size_t>(seconds * audio::kSampleRate), 0.0f);
  double phase = 0;
  std::size_t last_pulse = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / audio::kSampleRate;
    double st = 0;
    for (double a : accents) st = std::max(st, accent_semitones * std::max(0.0, 1.0 - std::abs(t - a) / 0.15));
    phase += base_hz * std::pow(2.0, st / 12.0) / audio::kSampleRate;
    if (phase >= 1.0) phase -= 1.0, last_pulse = i;
    const double since = static_cast<double>(i - last_pulse);
    s[i] = static_cast<float>(0.5 * std::exp(-since / 40.0) * std::sin(2 * std::numbers::pi * 700.0 * since / audio::kSampleRate));
  }
  return s;
}

scene::Animation still(double seconds, double fps) { return scene::rest_animation(seconds, fps, 1); }

TEST(BrowMotion, TheBrowsRiseOnEachPitchAccentAndNotOnAMonotone) {
  BrowMotionOptions every;
  every.raise_share = 1.0;  // every accent found gets its raise
  const std::vector<double> at = {1.0, 2.5, 4.0};
  const std::vector<BrowRaise> raises = brow_raises(intoned(5.0, 120.0, at, 4.0), every);
  ASSERT_EQ(raises.size(), at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    EXPECT_NEAR(raises[i].peak_s, at[i], 0.04) << "accent " << i;
    EXPECT_GT(raises[i].height, 0.2);
    EXPECT_LE(raises[i].height, 1.0);
  }
  EXPECT_TRUE(brow_raises(intoned(5.0, 120.0, {}, 0.0), every).empty()) << "a monotone has no accent";
  EXPECT_TRUE(brow_raises(intoned(5.0, 120.0, at, 1.0), every).empty()) << "a semitone is not an accent";
  // Two accents 0.5 s apart: only one raise (kMinBrowInterval).
  EXPECT_EQ(brow_raises(intoned(3.0, 120.0, {1.0, 1.5}, 4.0), every).size(), 1u);
}

TEST(BrowMotion, TheSameSeedGivesTheSameBrowsAndTheChannelsFollowTheRaises) {
  const std::vector<float> voice = intoned(12.0, 180.0, {1, 2.2, 3.4, 4.6, 5.8, 7, 8.2, 9.4, 10.6}, 5.0);
  BrowMotionOptions options;
  const std::vector<BrowRaise> a = brow_raises(voice, options);
  const std::vector<BrowRaise> b = brow_raises(voice, options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].peak_s, b[i].peak_s);
    EXPECT_EQ(a[i].height, b[i].height);
  }
  EXPECT_GT(a.size(), 2u) << "about 60 % of nine accents";
  EXPECT_LT(a.size(), 9u);
  bool differs = false;
  for (std::uint64_t seed = 2; seed < 6 && !differs; ++seed) {
    options.seed = seed;
    const std::vector<BrowRaise> c = brow_raises(voice, options);
    differs = c.size() != a.size() || (!c.empty() && c.front().peak_s != a.front().peak_s);
  }
  EXPECT_TRUE(differs) << "another seed picks other accents";

  scene::Animation anim = still(12.0, 25.0);
  add_brow_motion(anim, voice, BrowMotionOptions{});
  ASSERT_TRUE(anim.has_eyes);
  for (const BrowRaise& r : a) {
    const scene::FaceState at_peak = anim.at_time(r.peak_s);
    EXPECT_NEAR(at_peak.eyes.brow_raise_left, r.height, 0.05) << "at " << r.peak_s << " s";
    EXPECT_EQ(at_peak.eyes.brow_raise_left, at_peak.eyes.brow_raise_right);
    EXPECT_LT(anim.at_time(r.peak_s - kBrowRise - 0.05).eyes.brow_raise_left, 0.5f * at_peak.eyes.brow_raise_left)
        << "before the raise";
  }
  for (const scene::FaceState& f : anim.frames) {
    EXPECT_GE(f.eyes.brow_raise_left, 0.0f);
    EXPECT_LE(f.eyes.brow_raise_left, 1.0f);
  }
}

TEST(BrowMotion, SwitchedOffOrWithoutSamplesNothingChanges) {
  const std::vector<float> voice = intoned(5.0, 120.0, {1.0, 2.5, 4.0}, 4.0);
  BrowMotionOptions off;
  off.enabled = false;
  scene::Animation anim = still(5.0, 25.0);
  add_brow_motion(anim, voice, off);
  EXPECT_FALSE(anim.has_eyes);
  add_brow_motion(anim, {}, BrowMotionOptions{});
  EXPECT_FALSE(anim.has_eyes);
  for (const scene::FaceState& f : anim.frames) EXPECT_EQ(f.eyes.brow_raise_left, 0.0f);
}

TEST(BrowMotion, RealReadSpeechRaisesTheBrowsNowAndThen) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  int raises = 0;
  double seconds = 0;
  for (const char* clip : {"LJ001-0001", "LJ001-0009", "LJ001-0012"}) {
    const std::vector<float> voice = audio::read_speech(data / "ljspeech/wav" / (std::string(clip) + ".wav"));
    seconds += static_cast<double>(voice.size()) / audio::kSampleRate;
    BrowMotionOptions every;
    every.raise_share = 1.0;
    const std::vector<BrowRaise> r = brow_raises(voice, every);
    for (std::size_t i = 1; i < r.size(); ++i) EXPECT_GE(r[i].peak_s - r[i - 1].peak_s, kMinBrowInterval);
    raises += static_cast<int>(r.size());
  }
  // Read speech has a pitch accent every second or two; with the spacing rule, between one
  // raise in 5 s and one a second.
  EXPECT_GE(raises, static_cast<int>(seconds / 5.0)) << seconds << " s";
  EXPECT_LE(raises, static_cast<int>(seconds)) << seconds << " s";
}

}  // namespace
}  // namespace speechface::pipeline
