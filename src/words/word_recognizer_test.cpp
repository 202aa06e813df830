#include "words/word_recognizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "audio/audio.h"
#include "core/error.h"
#include "testing.h"

namespace speechface::words {
namespace {
namespace fs = std::filesystem;

// Debian's pocketsphinx-testdata: 16 kHz 16-bit raw clips of speakers nobody here trained on.
const fs::path kTestData = "/usr/share/pocketsphinx/test/data";

std::vector<float> raw_clip(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> samples;
  int16_t s = 0;
  while (in.read(reinterpret_cast<char*>(&s), sizeof s)) samples.push_back(static_cast<float>(s) / 32768.0f);
  return samples;
}

std::string joined(const std::vector<RecognizedWord>& words) {
  std::string s;
  for (const RecognizedWord& w : words) s += (s.empty() ? "" : " ") + w.word;
  return s;
}

const WordRecognizer& recognizer() {
  static const WordRecognizer r;
  return r;
}

TEST(WordRecognizer, RecognisesARealClipWithTimesAndPhones) {
  const std::vector<float> clip = raw_clip(kTestData / "goforward.raw");
  ASSERT_GT(clip.size(), 16000u) << "pocketsphinx-testdata is not installed (tools/install-deps.sh)";
  const std::vector<RecognizedWord> words = recognizer().recognize(clip);
  EXPECT_EQ(joined(words), "go forward ten meters");
  for (std::size_t i = 0; i < words.size(); ++i) {
    EXPECT_FALSE(words[i].phones.empty()) << words[i].word;
    EXPECT_LT(words[i].start_s, words[i].end_s);
    if (i > 0) {
      EXPECT_LE(words[i - 1].end_s, words[i].start_s + 1e-9);
    }
    EXPECT_GE(words[i].posterior, 0.0);
    EXPECT_LE(words[i].posterior, 1.0);
  }
  ASSERT_FALSE(words.empty());
  EXPECT_EQ(words[0].phones, (std::vector<std::string>{"G", "OW"}));
  EXPECT_LE(words.back().end_s, static_cast<double>(clip.size()) / 16000.0 + 1e-9);
}

// The same words whether the recording is decoded whole or in pieces cut at its pauses,
// and with one decoder or two at a time.
TEST(WordRecognizer, ChunkedAndParallelDecodingAgree) {
  std::vector<float> clip = raw_clip(kTestData / "goforward.raw");
  ASSERT_FALSE(clip.empty());
  const std::vector<float> gap(16000 * 1, 0.0f);
  std::vector<float> twice = clip;
  twice.insert(twice.end(), gap.begin(), gap.end());
  twice.insert(twice.end(), clip.begin(), clip.end());
  WordRecognizerOptions one;
  one.threads = 1;
  const WordRecognizer serial(one);
  const std::vector<RecognizedWord> a = serial.recognize(twice), b = recognizer().recognize(twice);
  EXPECT_EQ(joined(a), "go forward ten meters go forward ten meters");
  EXPECT_EQ(joined(a), joined(b));
  EXPECT_GE(speech_chunks(twice, one).size(), 2u) << "the second of silence is a pause";
  ASSERT_EQ(a.size(), 8u);
  EXPECT_NEAR(a[4].start_s - a[0].start_s, static_cast<double>(clip.size() + gap.size()) / 16000.0, 0.05);
}

TEST(WordRecognizer, SilenceGivesNoWords) {
  EXPECT_TRUE(recognizer().recognize(std::vector<float>(16000 * 2, 0.0f)).empty());
  EXPECT_TRUE(speech_chunks(std::vector<float>(16000, 0.0f), {}).empty());
}

TEST(WordRecognizer, AMissingOrDamagedModelNamesThePath) {
  testing::TempDir dir;
  WordRecognizerOptions o;
  o.model_dir = dir.path() / "nowhere";
  const std::string missing = testing::error_message([&] { WordRecognizer r(o); });
  EXPECT_NE(missing.find((dir.path() / "nowhere" / "en-us").string()), std::string::npos) << missing;
  EXPECT_NE(missing.find("acoustic model folder is missing"), std::string::npos) << missing;
  // A folder with the parts' names but not their contents: the decoder will not start.
  fs::create_directories(dir.path() / "bad" / "en-us");
  for (const char* f : {"en-us/mdef", "en-us/means", "en-us.lm.bin"}) std::ofstream(dir.path() / "bad" / f) << "junk";
  std::ofstream(dir.path() / "bad" / "cmudict-en-us.dict") << "go G OW\n";
  o.model_dir = dir.path() / "bad";
  const std::string damaged = testing::error_message([&] { WordRecognizer r(o); });
  EXPECT_NE(damaged.find((dir.path() / "bad").string()), std::string::npos) << damaged;
}

TEST(Dictionary, ReadsVariantsAndFoldsStress) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "d.dict") << "read R IY1 D\nread(2) R EH1 D\n\nthe DH AH0\n";
  const Pronunciations d = read_dictionary(dir.path() / "d.dict");
  EXPECT_EQ(d.entries.at("read(2)"), (std::vector<std::string>{"R", "EH", "D"}));
  EXPECT_EQ(d.entries.at("the"), (std::vector<std::string>{"DH", "AH"}));
  std::ofstream(dir.path() / "bad.dict") << "word\n";
  EXPECT_NE(testing::error_message([&] { read_dictionary(dir.path() / "bad.dict"); }).find("bad.dict:1:1"),
            std::string::npos);
}

}  // namespace
}  // namespace speechface::words
