#include "audio/audio.h"

#include <gtest/gtest.h>
#include <samplerate.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/error.h"
#include "testing.h"

namespace speechface::audio {
namespace {
namespace fs = std::filesystem;

// Writes interleaved float samples through libsndfile in the given format.
void write_sound(const fs::path& path, const std::vector<float>& interleaved, int rate, int channels, int format) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  EXPECT_EQ(sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size()) / channels),
            static_cast<sf_count_t>(interleaved.size()) / channels);
  sf_close(f);
}

std::vector<float> sine(double hz, double amplitude, int rate, int count) {
  std::vector<float> s(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) s[i] = static_cast<float>(amplitude * std::sin(2.0 * std::numbers::pi * hz * i / rate));
  return s;
}

// Frequency from the zero crossings of the middle half (away from filter start-up).
double crossing_frequency(const std::vector<float>& s, int rate) {
  const size_t begin = s.size() / 4, end = 3 * s.size() / 4;
  size_t first = 0, last = 0, crossings = 0;
  for (size_t i = begin + 1; i < end; ++i) {
    if ((s[i - 1] < 0.0f) != (s[i] < 0.0f)) {
      if (crossings == 0) first = i;
      last = i;
      ++crossings;
    }
  }
  return (static_cast<double>(crossings) - 1.0) / 2.0 / (static_cast<double>(last - first) / rate);
}

std::string error_of(const fs::path& path) {
  try {
    read_speech(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Audio, ReadsRealSpeechAsIs) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const fs::path wav = data / "ljspeech/wav/LJ001-0001.wav";
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  std::vector<short> raw(static_cast<size_t>(info.frames));
  sf_readf_short(f, raw.data(), info.frames);
  sf_close(f);
  ASSERT_EQ(info.samplerate, kSampleRate);

  const std::vector<float> speech = read_speech(wav);
  ASSERT_EQ(speech.size(), raw.size());  // 16 kHz mono: no resampling, no mixing
  double peak = 0.0;
  for (size_t i = 0; i < raw.size(); i += 997) EXPECT_FLOAT_EQ(speech[i], raw[i] / 32768.0f) << "sample " << i;
  for (float s : speech) peak = std::max(peak, static_cast<double>(std::abs(s)));
  EXPECT_GT(peak, 0.1);  // real speech, not silence
  EXPECT_LE(peak, 1.0);
  EXPECT_NEAR(duration_seconds(wav), static_cast<double>(raw.size()) / kSampleRate, 1e-9);
}

// The reader resamples block by block; libsamplerate carries its filter state across
// blocks, so the result must be the one-shot conversion of the whole signal.
TEST(Audio, StreamedResamplingEqualsOneShotConversion) {
  testing::TempDir dir;
  const fs::path wav = dir.path() / "chirp44k.wav";
  const int rate = 44100, count = 3 * rate + 777;  // many reader blocks, a ragged end
  std::vector<float> signal(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / rate;
    signal[static_cast<size_t>(i)] = static_cast<float>(0.4 * std::sin(2.0 * std::numbers::pi * (200.0 + 900.0 * t) * t));
  }
  write_sound(wav, signal, rate, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT);

  std::vector<float> whole(static_cast<size_t>(count) * kSampleRate / rate + 64);
  SRC_DATA data{};
  data.data_in = signal.data();
  data.input_frames = count;
  data.data_out = whole.data();
  data.output_frames = static_cast<long>(whole.size());
  data.src_ratio = static_cast<double>(kSampleRate) / rate;
  ASSERT_EQ(src_simple(&data, SRC_SINC_BEST_QUALITY, 1), 0);
  whole.resize(static_cast<size_t>(data.output_frames_gen));

  SpeechReader reader(wav);
  std::vector<float> streamed, block;
  int blocks = 0;
  while (reader.read(block)) streamed.insert(streamed.end(), block.begin(), block.end()), ++blocks;
  EXPECT_GT(blocks, 10);
  ASSERT_NEAR(static_cast<double>(streamed.size()), static_cast<double>(whole.size()), 1.0);
  double worst = 0.0;
  for (size_t i = 0; i < std::min(streamed.size(), whole.size()); ++i)
    worst = std::max(worst, static_cast<double>(std::abs(streamed[i] - whole[i])));
  EXPECT_LT(worst, 1e-5);
  EXPECT_FALSE(reader.read(block));  // stays at the end
  EXPECT_TRUE(block.empty());
}

TEST(Audio, ResamplesStereo44kKeepingFrequencyAndLength) {
  testing::TempDir dir;
  const fs::path wav = dir.path() / "tone44k.wav";
  const int rate = 44100, count = 2 * rate;  // 2 s
  const std::vector<float> left = sine(1234.0, 0.5, rate, count);
  std::vector<float> interleaved;
  for (float s : left) {
    interleaved.push_back(s);
    interleaved.push_back(0.2f);  // right: a constant, so the mean is 0.5 * left + 0.1
  }
  write_sound(wav, interleaved, rate, 2, SF_FORMAT_WAV | SF_FORMAT_PCM_16);

  const std::vector<float> speech = read_speech(wav);
  EXPECT_NEAR(static_cast<double>(speech.size()), 2.0 * kSampleRate, 2.0);
  EXPECT_NEAR(duration_seconds(wav), 2.0, 1e-9);
  double mean = 0.0, peak = 0.0;
  for (size_t i = speech.size() / 4; i < 3 * speech.size() / 4; ++i) {
    mean += speech[i];
    peak = std::max(peak, static_cast<double>(std::abs(speech[i] - 0.1f)));
  }
  mean /= static_cast<double>(speech.size() / 2);
  EXPECT_NEAR(mean, 0.1, 2e-3);
  EXPECT_NEAR(peak, 0.25, 5e-3);  // amplitude 0.5 halved by the mixdown
  std::vector<float> centred(speech);
  for (float& s : centred) s -= 0.1f;
  EXPECT_NEAR(crossing_frequency(centred, kSampleRate), 1234.0, 1.0);
}

TEST(Audio, ReadsEightBitTwentyFourBitFloatAndFlac) {
  testing::TempDir dir;
  const std::vector<float> tone = sine(440.0, 0.6, kSampleRate, kSampleRate / 2);
  struct Case {
    const char* name;
    int format;
    double tolerance;  // about one quantisation step
  } cases[] = {{"u8.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_U8, 1.5 / 128},  // a 1/128 step plus libsndfile's u8 rounding
               {"s24.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 1.0 / 8388608 * 2},
               {"f32.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1e-7},
               {"s16.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 1.0 / 32768 * 2}};
  for (const Case& c : cases) {
    const fs::path path = dir.path() / c.name;
    write_sound(path, tone, kSampleRate, 1, c.format);
    const std::vector<float> got = read_speech(path);
    ASSERT_EQ(got.size(), tone.size()) << c.name;
    double worst = 0.0;
    for (size_t i = 0; i < tone.size(); ++i) worst = std::max(worst, static_cast<double>(std::abs(got[i] - tone[i])));
    EXPECT_LE(worst, c.tolerance) << c.name;
  }
}

TEST(Audio, FloatAboveFullScaleIsClamped) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "loud.wav";
  write_sound(path, sine(100.0, 1.5, kSampleRate, 1600), kSampleRate, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT);
  const std::vector<float> got = read_speech(path);
  EXPECT_EQ(*std::max_element(got.begin(), got.end()), 1.0f);
  EXPECT_EQ(*std::min_element(got.begin(), got.end()), -1.0f);
}

TEST(Audio, VeryShortFilesWork) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "short.wav";
  write_sound(path, {0.1f, 0.2f, 0.3f, 0.2f, 0.1f, 0.0f, -0.1f, -0.2f, -0.3f, -0.2f, -0.1f}, 44100, 1,
              SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  const std::vector<float> got = read_speech(path);
  EXPECT_GE(got.size(), 3u);  // 11 samples at 44.1 kHz are 4 at 16 kHz
  EXPECT_LE(got.size(), 5u);
}

// Issue 19: a header claiming 100 Hz is damage, not speech (and beyond libsamplerate's ratio).
TEST(Audio, AbsurdSampleRatesAreRefusedNamingTheRate) {
  testing::TempDir dir;
  const fs::path path = dir.path() / "slow.wav";
  write_sound(path, sine(10.0, 0.5, 100, 300), 100, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  const std::string m = error_of(path);
  EXPECT_NE(m.find("slow.wav: a sample rate of 100 Hz is not a speech recording's"), std::string::npos) << m;
}

// The first half of a file, as a cut-off download or copy leaves it.
fs::path write_first_half(const fs::path& whole, const fs::path& cut) {
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  return cut;
}

TEST(Audio, TruncatedFilesAreErrorsNamingTheFile) {
  testing::TempDir dir;
  const std::vector<float> tone = sine(300.0, 0.5, kSampleRate, kSampleRate);
  struct Case {
    const char* name;
    int format;
  } cases[] = {{"cut_download.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16}, {"cut_download.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16}};
  for (const Case& c : cases) {
    const fs::path whole = dir.path() / (std::string("whole_") + c.name);
    write_sound(whole, tone, kSampleRate, 1, c.format);
    EXPECT_NO_THROW(read_speech(whole));  // the same file whole is fine
    const fs::path cut = write_first_half(whole, dir.path() / c.name);
    const std::string message = error_of(cut);
    EXPECT_NE(message.find(cut.string()), std::string::npos) << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  }
  EXPECT_THROW(duration_seconds(dir.path() / "cut_download.wav"), Error);  // seen in the WAV header alone
}

// A LIST entry longer than its chunk hung libsndfile 1.2 (the 81-byte file the fuzzer found,
// tests/fuzz/regressions/wav/, docs/reliability.md);
// it is refused by offset, and a well-formed LIST chunk still reads.
TEST(Audio, ALongerListEntryThanItsChunkIsRefusedByOffsetAndAGoodListReads) {
  const fs::path damaged =
      fs::path(SPEECHFACE_SOURCE_DIR) / "tests/fuzz/regressions/wav/list_entry_longer_than_chunk.wav";
  ASSERT_EQ(fs::file_size(damaged), 81u);
  const std::string message = error_of(damaged);
  EXPECT_NE(message.find(damaged.string()), std::string::npos) << message;
  EXPECT_NE(message.find("byte 48: a LIST entry"), std::string::npos) << message;
  EXPECT_NE(message.find("damaged WAV"), std::string::npos) << message;

  testing::TempDir dir;
  const fs::path titled = dir.path() / "titled.wav";
  SF_INFO info{};
  info.samplerate = kSampleRate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* out = sf_open(titled.c_str(), SFM_WRITE, &info);
  ASSERT_NE(out, nullptr);
  sf_set_string(out, SF_STR_TITLE, "a title in a LIST INFO chunk");
  const std::vector<float> tone = sine(300.0, 0.5, kSampleRate, kSampleRate);
  sf_write_float(out, tone.data(), static_cast<sf_count_t>(tone.size()));
  sf_close(out);
  EXPECT_EQ(read_speech(titled).size(), tone.size());
}

TEST(Audio, EmptyMissingAndNonAudioFilesAreErrorsNamingTheFile) {
  testing::TempDir dir;
  const fs::path empty = dir.path() / "empty.wav", text = dir.path() / "notes.wav",
                 header_only = dir.path() / "header_only.wav", missing = dir.path() / "missing.wav";
  std::ofstream(empty).close();
  std::ofstream(text) << "this is not audio at all, just some words in a file\n";
  write_sound(header_only, {}, kSampleRate, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  for (const fs::path& p : {empty, text, header_only, missing}) {
    const std::string message = error_of(p);
    EXPECT_NE(message.find(p.string()), std::string::npos) << message;
  }
  EXPECT_NE(error_of(empty).find("empty"), std::string::npos);
  EXPECT_NE(error_of(text).find("not audio"), std::string::npos);
  EXPECT_NE(error_of(header_only).find("no samples"), std::string::npos);
  EXPECT_NE(error_of(missing).find("no such file"), std::string::npos);
}

}  // namespace
}  // namespace speechface::audio
