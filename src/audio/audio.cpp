#include "audio/audio.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"

namespace speechface::audio {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

SndfileHandle open_sound(const std::filesystem::path& path, SF_INFO& info) {
  if (!std::filesystem::exists(path)) fail_in_file(path, "no such file");
  if (std::filesystem::is_directory(path)) fail_in_file(path, "is a folder, expected an audio file");
  if (std::filesystem::file_size(path) == 0) fail_in_file(path, "empty file, expected audio (WAV, FLAC, OGG...)");
  info = SF_INFO{};
  SndfileHandle file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    fail_in_file(path, std::string("not audio that libsndfile can read (") + sf_strerror(nullptr) +
                           "); expected WAV, FLAC, OGG, AIFF or another libsndfile format");
  }
  if (info.channels < 1 || info.samplerate < 1) fail_in_file(path, "header gives no channels or no sample rate");
  return file;
}

// libsndfile quietly shortens a file whose header promises more audio than the file
// holds (it reads what is there) and notes it in its log as "data : N (should be M)".
// A cut-off download or copy must not pass as a shorter recording, so that note is an
// error. Streaming writers put 0 or 0xFFFFFFFF in the size field on purpose: not an error.
void reject_truncation(SNDFILE* file, const std::filesystem::path& path) {
  std::string log(8192, '\0');
  sf_command(file, SFC_GET_LOG_INFO, log.data(), static_cast<int>(log.size()));
  log.resize(std::min(log.find('\0'), log.size()));
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string chunk, colon;
    unsigned long long claimed = 0;
    words >> chunk >> colon >> claimed;
    if (chunk != "data" && chunk != "SSND") continue;  // RIFF/W64 and AIFF sample chunks
    const auto should = line.find("(should be ");
    if (should == std::string::npos) continue;
    const unsigned long long actual = std::strtoull(line.c_str() + should + 11, nullptr, 10);
    if (claimed == 0 || claimed >= 0xFFFFFFF0ull) continue;
    if (claimed > actual) {
      fail_in_file(path, "truncated: the header promises " + std::to_string(claimed) + " bytes of samples, the file holds " +
                             std::to_string(actual));
    }
  }
}

std::vector<float> mix_to_mono(const std::vector<float>& interleaved, int channels) {
  if (channels == 1) return interleaved;
  const size_t frames = interleaved.size() / static_cast<size_t>(channels);
  std::vector<float> mono(frames);
  for (size_t i = 0; i < frames; ++i) {
    float sum = 0.0f;
    for (int c = 0; c < channels; ++c) sum += interleaved[i * static_cast<size_t>(channels) + static_cast<size_t>(c)];
    mono[i] = sum / static_cast<float>(channels);
  }
  return mono;
}

std::vector<float> resample(const std::vector<float>& in, int from_rate, const std::filesystem::path& path) {
  if (from_rate == kSampleRate) return in;
  const double ratio = static_cast<double>(kSampleRate) / from_rate;
  // The exact output length is round(N * ratio); libsamplerate may produce one less at
  // the very end, so the buffer has room for a few more and is trimmed to what it made.
  std::vector<float> out(static_cast<size_t>(static_cast<double>(in.size()) * ratio) + 16);
  SRC_DATA data{};
  data.data_in = in.data();
  data.input_frames = static_cast<long>(in.size());
  data.data_out = out.data();
  data.output_frames = static_cast<long>(out.size());
  data.src_ratio = ratio;
  if (const int err = src_simple(&data, SRC_SINC_BEST_QUALITY, 1); err != 0) {
    fail_in_file(path, std::string("resampling to 16 kHz failed: ") + src_strerror(err));
  }
  out.resize(static_cast<size_t>(data.output_frames_gen));
  return out;
}

}  // namespace

std::vector<float> read_speech(const std::filesystem::path& path) {
  SF_INFO info;
  SndfileHandle file = open_sound(path, info);
  reject_truncation(file.get(), path);
  if (info.frames <= 0) fail_in_file(path, "contains no samples");

  // Read to the end rather than trusting the header's count: for MP3 without a Xing
  // header libsndfile can only estimate it.
  const auto channels = static_cast<size_t>(info.channels);
  std::vector<float> interleaved;
  interleaved.reserve(static_cast<size_t>(info.frames) * channels);
  std::vector<float> block(4096 * channels);
  sf_count_t got = 0;
  for (sf_count_t n; (n = sf_readf_float(file.get(), block.data(), 4096)) > 0; got += n) {
    interleaved.insert(interleaved.end(), block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n * info.channels));
  }
  const bool decode_error = sf_error(file.get()) != SF_ERR_NO_ERROR;
  const bool estimated_length = (info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG;
  if (decode_error || (got < info.frames && !estimated_length)) {
    // FLAC/OGG cut short are found here (the WAV case above, from the header): the
    // stream ends, or loses sync, before the frame count its header gives.
    fail_in_file(path, "truncated or damaged: " + std::to_string(got) + " of the " + std::to_string(info.frames) +
                           " sample frames the header promises could be decoded" +
                           (decode_error ? std::string(" (libsndfile: ") + sf_strerror(file.get()) + ")" : ""));
  }
  if (got == 0) fail_in_file(path, "contains no samples");

  std::vector<float> speech = resample(mix_to_mono(interleaved, info.channels), info.samplerate, path);
  // Float files may exceed full scale and the sinc filter rings slightly past it; the
  // contract is [-1, 1].
  for (float& s : speech) s = std::clamp(s, -1.0f, 1.0f);
  return speech;
}

double duration_seconds(const std::filesystem::path& path) {
  SF_INFO info;
  SndfileHandle file = open_sound(path, info);
  reject_truncation(file.get(), path);
  return static_cast<double>(info.frames) / info.samplerate;
}

}  // namespace speechface::audio
