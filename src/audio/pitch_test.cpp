#include "audio/pitch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <random>

#include "audio/audio.h"
#include "core/subprocess.h"
#include "testing.h"

namespace speechface::audio {
namespace {

// A glottal-like pulse train (a decaying resonance per period) at `hz`, `seconds` long.
std::vector<float> voiced(double hz, double seconds) {
  std::vector<float> s(static_cast<std::size_t>(seconds * kSampleRate), 0.0f);
  const double period = kSampleRate / hz;
  for (double start = 0; start < static_cast<double>(s.size()); start += period)
    for (int i = 0; i < 200 && start + i < static_cast<double>(s.size()); ++i)
      s[static_cast<std::size_t>(start) + static_cast<std::size_t>(i)] +=
          static_cast<float>(0.5 * std::exp(-i / 40.0) * std::sin(2 * std::numbers::pi * 700.0 * i / kSampleRate));
  return s;
}

double median_voiced(const std::vector<double>& f0) {
  std::vector<double> v;
  for (double x : f0)
    if (x > 0) v.push_back(x);
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(Pitch, FindsThePeriodOfALowAndAHighVoice) {
  for (const double hz : {95.0, 140.0, 230.0, 310.0}) {
    const std::vector<double> f0 = track_pitch(voiced(hz, 0.5));
    EXPECT_EQ(f0.size(), 50u);
    int voiced_frames = 0;
    for (double x : f0) voiced_frames += x > 0 ? 1 : 0;
    EXPECT_GE(voiced_frames, 45) << hz << " Hz";
    EXPECT_NEAR(median_voiced(f0), hz, 0.01 * hz) << hz << " Hz";
  }
}

TEST(Pitch, SilenceAndNoiseAreUnvoiced) {
  std::vector<float> s(8000, 0.0f);
  for (double x : track_pitch(s)) EXPECT_EQ(x, 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 0.2f);
  for (float& x : s) x = normal(rng);
  int voiced_frames = 0;
  for (double x : track_pitch(s)) voiced_frames += x > 0 ? 1 : 0;
  EXPECT_LE(voiced_frames, 3) << "white noise has no period";
}

TEST(Pitch, AgreesWithSptksRaptOnRealSpeech) {
  // An independent tracker on the same real recording: SPTK's RAPT (Talkin 1995), from
  // Debian's sptk (tools/install-deps.sh). These LJ Speech copies were processed before
  // they reached us: their voice sits near 108 Hz, and both trackers must say so.
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const std::string sptk = "/usr/libexec/sptk/bin";
  if (!std::filesystem::exists(sptk + "/pitch")) {
    if (testing::in_ci()) FAIL() << "sptk is not installed";
    GTEST_SKIP() << "sptk is not installed";
  }
  const std::filesystem::path wav = data / "ljspeech/wav/LJ001-0001.wav";
  const std::vector<float> samples = read_speech(wav);
  testing::TempDir dir;
  {
    std::ofstream raw(dir.path() / "x.raw", std::ios::binary);
    for (float x : samples) {
      const auto v = static_cast<int16_t>(std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f));
      raw.write(reinterpret_cast<const char*>(&v), sizeof v);
    }
  }
  // RAPT at the same 10 ms hop; its frames line up best with ours one frame on.
  const std::string command = sptk + "/x2x +sf < x.raw | " + sptk + "/pitch -a 0 -s 16 -p 160 -L 60 -H 400 -o 1 | " +
                              sptk + "/x2x +fa > rapt.txt";
  ASSERT_EQ(run_program({"/bin/sh", "-c", command}, dir.path()), 0);
  std::vector<double> rapt;
  std::ifstream in(dir.path() / "rapt.txt");
  for (double x; in >> x;) rapt.push_back(x);
  const std::vector<double> ours = track_pitch(samples);
  std::vector<double> ratio;
  int voiced_both = 0, ours_voiced = 0;
  for (std::size_t t = 0; t < ours.size(); ++t) {
    const std::size_t r = t + 1;
    if (ours[t] > 0) ++ours_voiced;
    if (ours[t] > 0 && r < rapt.size() && rapt[r] > 0) {
      ++voiced_both;
      ratio.push_back(std::abs(std::log(ours[t] / rapt[r])));
    }
  }
  ASSERT_GT(voiced_both, 150);
  std::sort(ratio.begin(), ratio.end());
  EXPECT_LT(ratio[ratio.size() / 2], std::log(1.03)) << "median disagreement under 3 %";
  const auto octave_errors = std::count_if(ratio.begin(), ratio.end(), [](double x) { return x > std::log(1.5); });
  EXPECT_LT(static_cast<double>(octave_errors), 0.05 * static_cast<double>(ratio.size())) << "few octave errors";
  EXPECT_NEAR(median_voiced(ours), 108.0, 8.0);
  EXPECT_GT(ours_voiced, static_cast<int>(ours.size()) / 4) << "read speech is largely voiced";
}

}  // namespace
}  // namespace speechface::audio
