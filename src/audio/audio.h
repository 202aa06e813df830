// Speech in: any file libsndfile reads (WAV of 8/16/24/32-bit or float, FLAC, OGG, ...),
// any sample rate and channel count, becomes mono 16 kHz float samples in [-1, 1].
#pragma once
#include <filesystem>
#include <vector>

namespace speechface::audio {

// The rate the whole speech half works at (the paper's 16 kHz).
constexpr int kSampleRate = 16000;

// Reads `path`, mixes the channels down to their mean and resamples to kSampleRate with
// libsamplerate (SRC_SINC_BEST_QUALITY). Throws Error naming the file when it is missing,
// empty, truncated or not audio.
std::vector<float> read_speech(const std::filesystem::path& path);

// Length of the recording in seconds, from the header alone (no decoding; for MP3 without
// a Xing header that is libsndfile's estimate). A WAV truncated on disk is an Error here too.
double duration_seconds(const std::filesystem::path& path);

}  // namespace speechface::audio
