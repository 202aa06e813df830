#include "audio/audio.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/file.h"

namespace speechface::audio {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

std::uint32_t little_endian_u32(const unsigned char* b) {
  return b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

// A WAV's LIST chunk whose entries claim more bytes than the chunk holds sends libsndfile
// 1.2 (Debian 12) into a loop that does not end (found by fuzzing: an 81-byte file). Such an
// entry is damage, so the chunks before the audio are walked first and it is refused by
// offset. Only LIST entries are checked: streaming writers leave the data chunk's size
// (and RIFF's) at 0 or 0xFFFFFFFF on purpose, and libsndfile reads those.
void reject_damaged_lists(const std::filesystem::path& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[12];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) || std::memcmp(head, "RIFF", 4) != 0 ||
      std::memcmp(head + 8, "WAVE", 4) != 0)
    return;  // not RIFF/WAVE: libsndfile's own checks
  std::uintmax_t at = 12;
  for (int chunk = 0; chunk < 64 && at + 8 <= file_size; ++chunk) {
    unsigned char h[8];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return;
    const std::uintmax_t size = little_endian_u32(h + 4);
    if (std::memcmp(h, "data", 4) == 0) return;  // the audio: its size may be a streaming placeholder
    if (std::memcmp(h, "LIST", 4) == 0) {
      const std::uintmax_t end = at + 8 + size;
      if (end > file_size)
        fail_in_file(path, "byte " + std::to_string(at) + ": a LIST chunk of " + std::to_string(size) +
                               " bytes, but the file ends " + std::to_string(file_size - at - 8) +
                               " bytes later: a damaged WAV");
      // Entries (id, size, body) after the 4-byte list type must end inside the chunk.
      for (std::uintmax_t e = at + 12; e + 8 <= end;) {
        unsigned char eh[8];
        in.seekg(static_cast<std::streamoff>(e));
        if (!in.read(reinterpret_cast<char*>(eh), sizeof eh)) return;
        const std::uintmax_t entry_end = e + 8 + little_endian_u32(eh + 4);
        if (entry_end > end)
          fail_in_file(path, "byte " + std::to_string(e) + ": a LIST entry of " + std::to_string(entry_end - e - 8) +
                                 " bytes in a LIST chunk that ends " + std::to_string(end - e - 8) +
                                 " bytes later: a damaged WAV");
        e = entry_end + (entry_end & 1);  // entries are padded to even lengths
      }
    }
    at += 8 + size + (size & 1);
  }
}

SndfileHandle open_sound(const std::filesystem::path& path, SF_INFO& info) {
  // A FIFO or a device (`animate /dev/null`) is refused before libsndfile opens it.
  const std::uintmax_t file_size = require_regular_file(path, "the recording", kMaxAudioFileBytes);
  if (file_size == 0) fail_in_file(path, "empty file, expected audio (WAV, FLAC, OGG...)");
  reject_damaged_lists(path, file_size);
  info = SF_INFO{};
  SndfileHandle file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    fail_in_file(path, std::string("not audio that libsndfile can read (") + sf_strerror(nullptr) +
                           "); expected WAV, FLAC, OGG, AIFF or another libsndfile format");
  }
  if (info.channels < 1 || info.samplerate < 1) fail_in_file(path, "header gives no channels or no sample rate");
  // Below 4 kHz a recording holds no speech band worth analysing (telephone speech is 8 kHz),
  // and libsamplerate cannot convert by more than a factor of 256 anyway; above 768 kHz no
  // audio interface records. Such a header is damage, not a recording.
  if (info.samplerate < kMinSampleRate || info.samplerate > kMaxSampleRate)
    fail_in_file(path, "a sample rate of " + std::to_string(info.samplerate) + " Hz is not a speech recording's (expected " +
                           std::to_string(kMinSampleRate) + ".." + std::to_string(kMaxSampleRate) + " Hz)");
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

struct ResamplerCloser {
  void operator()(SRC_STATE* state) const { src_delete(state); }
};

constexpr sf_count_t kBlockFrames = 4096;

}  // namespace

struct SpeechReader::State {
  std::filesystem::path path;
  SF_INFO info{};
  SndfileHandle file;
  std::unique_ptr<SRC_STATE, ResamplerCloser> resampler;  // null for a 16 kHz file
  std::vector<float> interleaved, mono;
  sf_count_t decoded = 0;
  bool input_done = false, finished = false;

  // Next block of mono samples at the file's rate; empty at the end of the file.
  void decode_block() {
    const auto channels = static_cast<size_t>(info.channels);
    interleaved.resize(static_cast<size_t>(kBlockFrames) * channels);
    const sf_count_t n = sf_readf_float(file.get(), interleaved.data(), kBlockFrames);
    mono.resize(static_cast<size_t>(std::max<sf_count_t>(n, 0)));
    for (size_t i = 0; i < mono.size(); ++i) {
      // The mean of the channels: keeps a mono file's level and cannot clip.
      float sum = 0.0f;
      for (size_t c = 0; c < channels; ++c) sum += interleaved[i * channels + c];
      mono[i] = channels == 1 ? sum : sum / static_cast<float>(channels);
    }
    if (n > 0) decoded += n;
    if (n <= 0) input_done = true;
  }

  void check_complete() {
    const bool decode_error = sf_error(file.get()) != SF_ERR_NO_ERROR;
    const bool estimated_length = (info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG;
    if (decode_error || (decoded < info.frames && !estimated_length)) {
      // FLAC/OGG cut short are found here (the WAV case in the constructor, from the
      // header): the stream ends, or loses sync, before the frame count its header gives.
      fail_in_file(path, "truncated or damaged: " + std::to_string(decoded) + " of the " +
                             std::to_string(info.frames) + " sample frames the header promises could be decoded" +
                             (decode_error ? std::string(" (libsndfile: ") + sf_strerror(file.get()) + ")" : ""));
    }
    if (decoded == 0) fail_in_file(path, "contains no samples");
  }
};

SpeechReader::SpeechReader(const std::filesystem::path& path) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  s.file = open_sound(path, s.info);
  reject_truncation(s.file.get(), path);
  if (s.info.frames <= 0) fail_in_file(path, "contains no samples");
  if (s.info.samplerate != kSampleRate) {
    int err = 0;
    s.resampler.reset(src_new(SRC_SINC_BEST_QUALITY, 1, &err));
    if (!s.resampler) fail_in_file(path, std::string("resampling to 16 kHz failed: ") + src_strerror(err));
  }
}

SpeechReader::~SpeechReader() = default;

const std::filesystem::path& SpeechReader::path() const { return state_->path; }

bool SpeechReader::read(std::vector<float>& block) {
  State& s = *state_;
  block.clear();
  // Read to the end rather than trusting the header's count: for MP3 without a Xing
  // header libsndfile can only estimate it.
  while (block.empty() && !s.finished) {
    if (!s.input_done) s.decode_block();
    if (s.input_done) s.check_complete();
    if (!s.resampler) {
      block.swap(s.mono);
      s.finished = s.input_done;
      continue;
    }
    // libsamplerate keeps its filter state between calls, so block boundaries do not
    // show in the output; after the last input it is called until it has flushed.
    const double ratio = static_cast<double>(kSampleRate) / s.info.samplerate;
    block.resize(static_cast<size_t>(static_cast<double>(s.mono.size()) * ratio) + 256);
    SRC_DATA data{};
    data.data_in = s.mono.data();
    data.input_frames = static_cast<long>(s.mono.size());
    data.src_ratio = ratio;
    data.end_of_input = s.input_done ? 1 : 0;
    size_t made = 0;
    for (;;) {
      data.data_out = block.data() + made;
      data.output_frames = static_cast<long>(block.size() - made);
      if (const int err = src_process(s.resampler.get(), &data); err != 0)
        fail_in_file(s.path, std::string("resampling to 16 kHz failed: ") + src_strerror(err));
      made += static_cast<size_t>(data.output_frames_gen);
      data.data_in += data.input_frames_used;
      data.input_frames -= data.input_frames_used;
      if (data.input_frames > 0 || (s.input_done && data.output_frames_gen > 0)) {
        if (block.size() - made < 256) block.resize(block.size() + 4096);
        continue;
      }
      break;
    }
    block.resize(made);
    if (s.input_done) s.finished = true;
  }
  // Float files may exceed full scale and the sinc filter rings slightly past it; the
  // contract is [-1, 1].
  for (float& x : block) x = std::clamp(x, -1.0f, 1.0f);
  return !block.empty() || !s.finished;
}

std::vector<float> read_speech(const std::filesystem::path& path) {
  SpeechReader reader(path);
  std::vector<float> speech, block;
  while (reader.read(block)) speech.insert(speech.end(), block.begin(), block.end());
  return speech;
}

double duration_seconds(const std::filesystem::path& path) {
  SF_INFO info;
  SndfileHandle file = open_sound(path, info);
  reject_truncation(file.get(), path);
  return static_cast<double>(info.frames) / info.samplerate;
}

}  // namespace speechface::audio
