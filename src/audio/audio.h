// Speech in: any file libsndfile reads (WAV of 8/16/24/32-bit or float, FLAC, OGG, ...),
// any sample rate and channel count, becomes mono 16 kHz float samples in [-1, 1].
#pragma once
#include <filesystem>
#include <memory>
#include <vector>

namespace speechface::audio {

// The rate the whole speech half works at (the paper's 16 kHz).
constexpr int kSampleRate = 16000;

// The file sample rates read_speech accepts, Hz.
inline constexpr int kMinSampleRate = 4000, kMaxSampleRate = 768000;

// Reads `path`, mixes the channels down to their mean and resamples to kSampleRate with
// libsamplerate (SRC_SINC_BEST_QUALITY). Throws Error naming the file when it is missing,
// empty, truncated, not audio or at a sample rate outside [kMinSampleRate, kMaxSampleRate].
std::vector<float> read_speech(const std::filesystem::path& path);

// The same samples as read_speech, a block at a time, so that an hour of audio needs no
// more memory than a block (the file is decoded, mixed and resampled as it is read).
class SpeechReader {
 public:
  explicit SpeechReader(const std::filesystem::path& path);  // errors as read_speech
  ~SpeechReader();
  SpeechReader(const SpeechReader&) = delete;
  SpeechReader& operator=(const SpeechReader&) = delete;

  // Replaces `block` with the next samples (a few thousand); false, with `block` empty,
  // once the file is done. A stream that ends before its header says is an Error here.
  bool read(std::vector<float>& block);
  const std::filesystem::path& path() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Length of the recording in seconds, from the header alone (no decoding; for MP3 without
// a Xing header that is libsndfile's estimate). A WAV truncated on disk is an Error here too.
double duration_seconds(const std::filesystem::path& path);

}  // namespace speechface::audio
