// The paper's 25-dimensional front end at 100 frames/s: 12 mel-cepstral coefficients
// c1..c12, their 12 deltas, and the delta of the log power. Every choice behind these
// numbers (pre-emphasis, filterbank, liftering, delta window, mean normalisation) is in
// docs/features.md.
#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace speechface::audio {

constexpr int kCepstra = 12;           // c1..c12 (c0 is left out, as in the paper)
constexpr int kFeatureDim = 25;        // 12 cepstra + 12 deltas + 1 delta log power
constexpr int kFrameShift = 160;       // 10 ms at 16 kHz
constexpr int kFrameLength = 512;      // 32 ms at 16 kHz

struct FeatureOptions {
  // Subtract each cepstral coefficient's mean over the utterance (removes the fixed
  // channel: microphone, room); see docs/features.md. Off only to compare with tools.
  bool mean_normalise = true;
  float pre_emphasis = 0.97f;     // y[n] = x[n] - a x[n-1]; 0 = none
  int mel_channels = 24;          // triangular filters on the mel scale
  float low_hz = 0.0f;            // filterbank range
  float high_hz = 8000.0f;        // (Nyquist at 16 kHz)
  int lifter = 22;                // HTK sinusoidal lifter L; 0 or 1 = none
  int delta_window = 2;           // regression deltas over +-2 frames (HTK DELTAWINDOW)
  // Vocal tract length normalisation: the frequency axis under the filterbank is scaled by
  // this factor (HTK's WARPFREQ, piecewise linear: alpha f up to a cut-off, then a straight
  // line to Nyquist so the band stays covered). 1 = none; speakers' factors lie in ~0.85-1.15.
  float warp = 1.0f;
};

// Frames of 16 kHz samples -> one row per frame, kFeatureDim columns.
// Frame t covers samples [t*kFrameShift, t*kFrameShift + kFrameLength), zero-padded past
// the end, so there are ceil(N / kFrameShift) frames (0 for no samples).
// Columns: 0..11 c1..c12, 12..23 their deltas, 24 delta log power.
Eigen::MatrixXf compute_features(std::span<const float> samples);
Eigen::MatrixXf compute_features(std::span<const float> samples, const FeatureOptions& options);

// The same features from samples that arrive in pieces: each frame is analysed as soon
// as its 512 samples are in, and only 13 numbers per frame are kept until finish() adds
// what needs the whole utterance (cepstral mean, energy floor, deltas). Results are
// identical to compute_features on the concatenated samples, however they are split.
class FeatureExtractor {
 public:
  FeatureExtractor();
  explicit FeatureExtractor(const FeatureOptions& options);
  ~FeatureExtractor();
  FeatureExtractor(FeatureExtractor&&) noexcept;
  FeatureExtractor& operator=(FeatureExtractor&&) noexcept;

  void push(std::span<const float> samples);
  long frames_so_far() const;
  long samples_so_far() const;
  // Zero-pads the last frames, then normalises and appends the deltas. Call once.
  Eigen::MatrixXf finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// A recording straight to features (audio/audio.h's SpeechReader into a FeatureExtractor):
// the samples are never held whole, so memory grows by ~5 kB per second of audio.
struct RecordingFeatures {
  Eigen::MatrixXf features;
  double seconds = 0.0;  // the 16 kHz samples read, in seconds
};
RecordingFeatures read_features(const std::filesystem::path& path, const FeatureOptions& options = {});

// Centre of frame t in seconds: t*10 ms + 16 ms, the instant the frame describes (what
// 100 Hz face markers are matched to).
double frame_time(int t);
// The frame whose centre is nearest to `seconds` (0 before the first centre), so
// frame_at_time(frame_time(t)) == t. Label times map to frames by the same centres
// (hmm::frame_at_label_time), not by HTK's [t, t + 1) x 10 ms (see docs/features.md).
int frame_at_time(double seconds);

}  // namespace speechface::audio
