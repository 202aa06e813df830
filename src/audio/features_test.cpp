#include "audio/features.h"
#include "core/subprocess.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>

#include "audio/audio.h"
#include "core/error.h"
#include "testing.h"

namespace speechface::audio {
namespace {
namespace fs = std::filesystem;

std::vector<float> noise(int count, float amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, amplitude);
  std::vector<float> s(static_cast<size_t>(count));
  for (float& x : s) x = normal(rng);
  return s;
}

TEST(Features, FrameCountIsCeilingOfSamplesOverShift) {
  const std::vector<float> s = noise(1000, 0.1f, 1);
  for (int n : {0, 1, 159, 160, 161, 512, 999}) {
    const Eigen::MatrixXf f = compute_features(std::span(s.data(), static_cast<size_t>(n)));
    EXPECT_EQ(f.rows(), (n + kFrameShift - 1) / kFrameShift) << n << " samples";
    EXPECT_EQ(f.cols(), kFeatureDim);
    EXPECT_TRUE(f.allFinite()) << n << " samples";
  }
}

TEST(Features, FrameTimesAreFrameCentres) {
  EXPECT_DOUBLE_EQ(frame_time(0), 0.016);    // 256 samples: the middle of the first 512
  EXPECT_DOUBLE_EQ(frame_time(100), 1.016);  // 100 frames a second
  for (int t : {0, 1, 7, 99, 12345}) EXPECT_EQ(frame_at_time(frame_time(t)), t);
  EXPECT_EQ(frame_at_time(0.0), 0);
  EXPECT_EQ(frame_at_time(-1.0), 0);
  EXPECT_EQ(frame_at_time(0.016 + 0.0049), 0);
  EXPECT_EQ(frame_at_time(0.016 + 0.0051), 1);
}

TEST(Features, MeanNormalisationCentresTheCepstra) {
  const std::vector<float> s = noise(16000, 0.1f, 2);
  FeatureOptions raw;
  raw.mean_normalise = false;
  const Eigen::MatrixXf normalised = compute_features(s), plain = compute_features(s, raw);
  for (int c = 0; c < kCepstra; ++c) {
    EXPECT_NEAR(normalised.col(c).mean(), 0.0f, 1e-4f) << "c" << c + 1;
    EXPECT_NEAR(normalised(10, c), plain(10, c) - plain.col(c).mean(), 1e-4f);
  }
  // Deltas do not depend on a constant offset.
  EXPECT_TRUE(normalised.rightCols(kFeatureDim - kCepstra).isApprox(plain.rightCols(kFeatureDim - kCepstra), 1e-5f));
}

// Gain is a constant in the log spectrum, i.e. only c0 and log power's level: c1..c12
// and all deltas must not move when the speaker is 6 dB quieter.
TEST(Features, IndependentOfGain) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::vector<float> speech = read_speech(data / "ljspeech/wav/LJ001-0009.wav");
  const Eigen::MatrixXf loud = compute_features(speech);
  for (float& s : speech) s *= 0.5f;
  const Eigen::MatrixXf quiet = compute_features(speech);
  ASSERT_EQ(loud.rows(), quiet.rows());
  const float max_diff = (loud - quiet).cwiseAbs().maxCoeff();
  EXPECT_LT(max_diff, 0.05f);  // only frames at the filterbank floor may differ at all
  EXPECT_GT(loud.leftCols(kCepstra).cwiseAbs().maxCoeff(), 1.0f);  // and the features are not trivially zero
}

// A tone whose amplitude grows as exp(r t) has log power growing 2 r per second, i.e.
// 0.02 r per 10 ms frame, and an unchanging spectral shape (zero cepstral deltas).
TEST(Features, DeltaLogPowerFollowsAGrowingTone) {
  const double rate = 3.0;  // per second
  std::vector<float> s(static_cast<size_t>(kSampleRate));
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / kSampleRate;
    s[i] = static_cast<float>(0.02 * std::exp(rate * t) * std::sin(2.0 * std::numbers::pi * 700.0 * t));
  }
  const Eigen::MatrixXf f = compute_features(s);
  for (int t = 10; t < f.rows() - 10; t += 7) {
    EXPECT_NEAR(f(t, 2 * kCepstra), 2.0 * rate * 0.01, 1e-3) << "frame " << t;
    EXPECT_LT(f.row(t).segment(kCepstra, kCepstra).cwiseAbs().maxCoeff(), 0.02f) << "frame " << t;
  }
}

// The whole real corpus: every clip reads, gives ceil(N/160) finite frames, and the
// normalised cepstra are centred. Prints the front end's speed (not asserted: shared CPUs).
TEST(Features, EveryLjspeechClip) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  double seconds_of_audio = 0.0, seconds_computing = 0.0;
  int clips = 0;
  for (const auto& entry : fs::directory_iterator(data / "ljspeech/wav")) {
    if (entry.path().extension() != ".wav") continue;
    const std::vector<float> speech = read_speech(entry.path());
    const auto start = std::chrono::steady_clock::now();
    const Eigen::MatrixXf f = compute_features(speech);
    seconds_computing += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    seconds_of_audio += static_cast<double>(speech.size()) / kSampleRate;
    ++clips;
    ASSERT_EQ(f.rows(), static_cast<Eigen::Index>((speech.size() + kFrameShift - 1) / kFrameShift)) << entry.path();
    ASSERT_TRUE(f.allFinite()) << entry.path();
    EXPECT_LT(f.leftCols(kCepstra).colwise().mean().cwiseAbs().maxCoeff(), 1e-3f) << entry.path();
  }
  EXPECT_GT(clips, 100);
  std::printf("%d clips, %.1f s of speech, features in %.3f s: real-time factor %.5f\n", clips, seconds_of_audio,
              seconds_computing, seconds_computing / seconds_of_audio);
}

// However the samples arrive, the extractor gives the features of the whole, bit for bit.
TEST(Features, StreamedInPiecesEqualsWholeUtterance) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const fs::path wav = data / "ljspeech" / "wav" / "LJ001-0001.wav";
  const std::vector<float> speech = read_speech(wav);
  const Eigen::MatrixXf whole = compute_features(speech);
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> piece(1, 3000);
  FeatureExtractor extractor;
  for (size_t at = 0; at < speech.size();) {
    const size_t n = std::min(piece(rng), speech.size() - at);
    extractor.push(std::span(speech).subspan(at, n));
    at += n;
  }
  EXPECT_EQ(extractor.samples_so_far(), static_cast<long>(speech.size()));
  const Eigen::MatrixXf pieces = extractor.finish();
  ASSERT_EQ(pieces.rows(), whole.rows());
  EXPECT_TRUE(pieces == whole);
  EXPECT_THROW(extractor.finish(), Error);

  const RecordingFeatures read = read_features(wav);  // reader -> extractor, never the whole file
  EXPECT_TRUE(read.features == whole);
  EXPECT_DOUBLE_EQ(read.seconds, static_cast<double>(speech.size()) / kSampleRate);
}

TEST(Features, RejectsImpossibleOptions) {
  const std::vector<float> s = noise(1600, 0.1f, 3);
  FeatureOptions few;
  few.mel_channels = 8;
  EXPECT_THROW(compute_features(s, few), Error);
  FeatureOptions range;
  range.high_hz = 9000.0f;
  EXPECT_THROW(compute_features(s, range), Error);
}

// ---- against SPTK (Debian's sptk 3.9), an implementation nobody here wrote ----------

bool sptk_available() { return speechface::run_program({"sh", "-c", "command -v sptk > /dev/null 2>&1"}) == 0; }

double correlation(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  const Eigen::ArrayXd x = a.cast<double>().array() - a.cast<double>().mean();
  const Eigen::ArrayXd y = b.cast<double>().array() - b.cast<double>().mean();
  return (x * y).sum() / std::sqrt((x * x).sum() * (y * y).sum());
}

// SPTK's `mfcc` with the same definition: 512-sample frames every 160 samples starting at
// sample 0 (`frame -n`), pre-emphasis 0.97, Hamming window, 512-point FFT magnitude,
// 24 mel channels over 0..8 kHz, floor 1 on 16-bit-scaled input (ours: 1/32768 on [-1,1]),
// DCT-II, lifter 22; then SPTK's `delta` for the 12 deltas. What differs: SPTK pre-emphasises each frame on its own (the frame's
// first sample has no predecessor) and so do we; what differs is only float vs double.
TEST(Features, MatchesSptkMfccOnRealSpeech) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  SPEECHFACE_REQUIRE(sptk_available(), "the sptk command (Debian package sptk) is not installed");
  testing::TempDir dir;
  for (const char* clip : {"LJ001-0001", "LJ003-0019"}) {
    const fs::path wav = data / "ljspeech/wav" / (std::string(clip) + ".wav");
    ASSERT_TRUE(fs::exists(wav)) << wav << ": a clip this test compares is missing from ../shared";
    const std::vector<float> speech = read_speech(wav);
    const fs::path raw = dir.path() / "speech.f32", out = dir.path() / "mfcc.f32";
    {
      std::ofstream f(raw, std::ios::binary);
      for (float s : speech) {
        const float scaled = s * 32768.0f;  // SPTK's log floor (-e 1) is meant for 16-bit values
        f.write(reinterpret_cast<const char*>(&scaled), sizeof scaled);
      }
    }
    const std::string command = "sptk frame -l 512 -p 160 -n '" + raw.string() +
                                "' | sptk mfcc -l 512 -L 512 -m 12 -n 24 -c 22 -a 0.97 -e 1 -s 16" +
                                " | sptk delta -l 12 -r 1 2 > '" +
                                out.string() + "'";
    // A fixed pipeline of our own temporary paths (quoted): sh joins the three SPTK tools.
    ASSERT_EQ(speechface::run_program({"sh", "-c", command}), 0) << command;

    std::ifstream in(out, std::ios::binary);
    std::vector<float> values(static_cast<size_t>(fs::file_size(out) / sizeof(float)));
    in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(fs::file_size(out)));
    // Rows: c1..c12 then their regression deltas (`delta -r 1 2`: HTK's +-2 frame window,
    // ends repeated), i.e. our columns 0..23 without mean normalisation.
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 2 * kCepstra, Eigen::RowMajor>> sptk(
        values.data(), static_cast<Eigen::Index>(values.size() / (2 * kCepstra)), 2 * kCepstra);

    FeatureOptions options;
    options.mean_normalise = false;
    const Eigen::MatrixXf ours = compute_features(speech, options).leftCols(2 * kCepstra);
    ASSERT_EQ(sptk.rows(), ours.rows()) << clip << ": both make ceil(N/160) frames";

    // Stated tolerance: the two agree to float rounding. Every coefficient correlates
    // > 0.9999 with SPTK's over the utterance, its RMS difference is below 0.1 % of the
    // coefficient's spread, and no single value differs by more than 0.01 (the
    // coefficients span about +-30).
    for (int c = 0; c < 2 * kCepstra; ++c) {
      const Eigen::VectorXf a = ours.col(c), b = sptk.col(c);
      const double r = correlation(a, b);
      const double rms = std::sqrt((a - b).cast<double>().squaredNorm() / static_cast<double>(a.size()));
      const double spread = std::sqrt((b.array() - b.mean()).cast<double>().square().mean());
      const double worst = (a - b).cwiseAbs().maxCoeff();
      EXPECT_GT(r, 0.9999) << clip << " column " << c;
      EXPECT_LT(rms / spread, 1e-3) << clip << " column " << c;
      EXPECT_LT(worst, 0.01) << clip << " column " << c << " (spread " << spread << ")";
      if (c == 0 || c == kCepstra - 1 || c == 2 * kCepstra - 1) {
        std::printf("%s column %d vs SPTK: r=%.7f rms/spread=%.2e max|diff|=%.2e\n", clip, c, r, rms / spread, worst);
      }
    }
  }
}

}  // namespace
}  // namespace speechface::audio
