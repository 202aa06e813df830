#include "hmm/training_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>

#include "core/error.h"
#include "hmm/train.h"
#include "testing.h"

namespace speechface::hmm {
namespace {
namespace fs = std::filesystem;

// A 16-bit mono PCM WAV of `seconds` of a tone (written by hand: 44-byte header).
void write_wav(const fs::path& path, double seconds, int rate = 16000) {
  const auto n = static_cast<uint32_t>(seconds * rate);
  std::ofstream f(path, std::ios::binary);
  auto u32 = [&](uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](uint16_t v) { f.write(reinterpret_cast<const char*>(&v), 2); };
  f.write("RIFF", 4), u32(36 + 2 * n), f.write("WAVEfmt ", 8), u32(16), u16(1), u16(1);
  u32(static_cast<uint32_t>(rate)), u32(static_cast<uint32_t>(2 * rate)), u16(2), u16(16), f.write("data", 4), u32(2 * n);
  for (uint32_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate;
    u16(static_cast<uint16_t>(static_cast<int16_t>(8000.0 * std::sin(2.0 * 3.14159265 * (200.0 + 300.0 * t) * t))));
  }
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(TrainingData, ReadsAudioAndTimedLabels) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "wav");
  fs::create_directories(dir.path() / "lab");
  write_wav(dir.path() / "wav/u1.wav", 1.0);
  write_wav(dir.path() / "wav/u2.wav", 0.5, 8000);
  // 100 ns units: silB 0-0.2 s, a 0.2-0.6 s, silB 0.6-1.0 s.
  write_text(dir.path() / "lab/u1.lab", "0 2000000 silB\n2000000 6000000 AH1\n6000000 10000000 silB\n");
  write_text(dir.path() / "lab/u2.lab", "0 5000000 AH0\n");
  UtteranceFiles folder;
  folder.add("u1", dir.path() / "wav/u1.wav", dir.path() / "lab/u1.lab");
  folder.add("u2", dir.path() / "wav/u2.wav", dir.path() / "lab/u2.lab");
  const auto data = load_utterances(folder, 2);
  ASSERT_EQ(data.size(), 2u);
  EXPECT_EQ(data[0].phones, (std::vector<std::string>{"silB", "AH", "silB"}));  // stress folded
  EXPECT_EQ(data[0].features.cols(), 25);
  EXPECT_NEAR(static_cast<double>(data[0].features.rows()), 100.0, 1.0);
  ASSERT_EQ(data[0].segments.size(), 3u);
  // The first frames whose window centres (10 t + 16 ms) are at or after 0.2 s and 0.6 s.
  EXPECT_EQ(data[0].segments[1].first, 19);
  EXPECT_EQ(data[0].segments[1].second, 59);
  EXPECT_NEAR(static_cast<double>(data[1].features.rows()), 50.0, 1.0);  // resampled from 8 kHz
}

TEST(TrainingData, LabelsLongerThanTheAudioAreAnError) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "wav");
  fs::create_directories(dir.path() / "lab");
  write_wav(dir.path() / "wav/u1.wav", 0.5);
  write_text(dir.path() / "lab/u1.lab", "0 20000000 a\n");
  UtteranceFiles folder;
  folder.add("u1", dir.path() / "wav/u1.wav", dir.path() / "lab/u1.lab");
  try {
    load_utterances(folder);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("u1.lab"), std::string::npos) << m;
    EXPECT_NE(m.find("the labels end at 2.00 s"), std::string::npos) << m;
    EXPECT_NE(m.find("has only 50 frames (0.50 s)"), std::string::npos) << m;
  }
  folder.add("u9", dir.path() / "wav/u9.wav", dir.path() / "lab/u1.lab");
  EXPECT_THROW(load_utterances(folder), Error);  // u9 has no audio
}

// Baum-Welch on real speech: a handful of ljspeech clips, flat start, a few passes.
TEST(TrainingData, BaumWelchIncreasesTheLikelihoodOnRealSpeech) {
  SPEECHFACE_REQUIRE_SHARED_DATA(shared);
  UtteranceFiles folder;  // the first 6 clips of the LJ Speech layout
  for (const char* n : {"LJ001-0001", "LJ001-0009", "LJ001-0012", "LJ001-0035", "LJ001-0045", "LJ001-0049"})
    folder.add(n, shared / "ljspeech/wav" / (std::string(n) + ".wav"), shared / "ljspeech/phones" / (std::string(n) + ".txt"));
  const auto data = load_utterances(folder);
  HmmSet set = flat_start(data, {});
  EXPECT_GE(set.model_count(), 30);  // ARPAbet phones found in the labels, plus sil / sp
  EXPECT_GE(set.find("AH"), 0);
  EXPECT_EQ(set.find("AH0"), -1);
  double previous = -1e300;
  for (int it = 0; it < 4; ++it) {
    const ReestimationResult r = baum_welch_iteration(set, data, 2);
    EXPECT_GT(r.log_likelihood, previous) << "iteration " << it;
    EXPECT_EQ(r.utterances, 6);
    previous = r.log_likelihood;
  }
}

}  // namespace
}  // namespace speechface::hmm
