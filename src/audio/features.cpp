#include "audio/features.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "audio/audio.h"
#include "core/error.h"

namespace speechface::audio {
namespace {

constexpr int kFftSize = 512;  // = kFrameLength, a power of two: no zero-padding needed
static_assert(kFftSize >= kFrameLength);

// Filterbank outputs below this are clamped before the log. It is HTK's floor of 1.0 on
// 16-bit sample values, in our [-1, 1] scale: only digital silence reaches it, and it
// keeps log(0) out of the cepstrum.
constexpr float kFilterbankFloor = 1.0f / 32768.0f;
// Log energies more than 50 dB below the utterance's loudest frame are raised to that
// level (HTK's SILFLOOR): the delta of log power must not swing on digital silence or on
// the zero padding after the last sample.
constexpr double kEnergyFloorDb = 50.0;

double hz_to_mel(double hz) { return 1127.01048 * std::log1p(hz / 700.0); }

// Triangular filters with centres equally spaced on the mel scale between low_hz and
// high_hz (edges at the neighbours' centres), applied to the magnitude of FFT bins
// 1 .. kFftSize/2-1 (DC and Nyquist left out), as SPTK's mfcc and HTK's HCopy do.
Eigen::MatrixXf mel_filterbank(const FeatureOptions& o) {
  const int channels = o.mel_channels;
  const double low = hz_to_mel(o.low_hz), high = hz_to_mel(o.high_hz);
  const double spacing = (high - low) / (channels + 1);
  Eigen::MatrixXf bank = Eigen::MatrixXf::Zero(channels, kFftSize / 2 + 1);
  const double nyquist = kSampleRate / 2.0, alpha = o.warp;
  // HTK's cut-off: the warp is linear up to 0.85 of Nyquist (scaled so alpha f stays below it).
  const double cut = 0.85 * nyquist * std::min(1.0, 1.0 / alpha);
  auto warped = [&](double f) {
    return f <= cut ? alpha * f : alpha * cut + (nyquist - alpha * cut) * (f - cut) / (nyquist - cut);
  };
  for (int k = 1; k < kFftSize / 2; ++k) {
    const double mel = hz_to_mel(warped(static_cast<double>(k) * kSampleRate / kFftSize));
    for (int j = 0; j < channels; ++j) {
      const double centre = low + (j + 1) * spacing;
      const double weight = 1.0 - std::abs(mel - centre) / spacing;
      if (weight > 0.0) bank(j, k) = static_cast<float>(weight);
    }
  }
  return bank;
}

// c_i = sqrt(2/n) sum_j log m_j cos(pi i (j - 1/2) / n), i = 1..12 (DCT-II, HTK's scale),
// each row already multiplied by the lifter 1 + L/2 sin(pi i / L).
Eigen::MatrixXf liftered_dct(const FeatureOptions& o) {
  const int n = o.mel_channels;
  Eigen::MatrixXf dct(kCepstra, n);
  for (int i = 1; i <= kCepstra; ++i) {
    const double lifter = o.lifter > 1 ? 1.0 + o.lifter / 2.0 * std::sin(std::numbers::pi * i / o.lifter) : 1.0;
    for (int j = 1; j <= n; ++j) {
      dct(i - 1, j - 1) =
          static_cast<float>(lifter * std::sqrt(2.0 / n) * std::cos(std::numbers::pi * i * (j - 0.5) / n));
    }
  }
  return dct;
}

// HTK's regression deltas: d_t = sum_th th (x_{t+th} - x_{t-th}) / (2 sum_th th^2), with
// the first and last frames repeated past the ends.
Eigen::MatrixXf regression_deltas(const Eigen::MatrixXf& x, int window) {
  const int frames = static_cast<int>(x.rows());
  Eigen::MatrixXf d = Eigen::MatrixXf::Zero(x.rows(), x.cols());
  if (window < 1) return d;
  float norm = 0.0f;
  for (int th = 1; th <= window; ++th) norm += static_cast<float>(2 * th * th);
  for (int t = 0; t < frames; ++t) {
    for (int th = 1; th <= window; ++th) {
      const int ahead = std::min(t + th, frames - 1), behind = std::max(t - th, 0);
      d.row(t) += static_cast<float>(th) * (x.row(ahead) - x.row(behind));
    }
  }
  return d / norm;
}

void check(const FeatureOptions& o) {
  if (!(o.warp >= 0.7f && o.warp <= 1.4f)) throw Error("features: warp must lie in [0.7, 1.4]");
  if (o.mel_channels < kCepstra + 1) throw Error("features: mel_channels must be at least 13 for 12 cepstra");
  if (!(o.low_hz >= 0.0f && o.low_hz < o.high_hz && o.high_hz <= kSampleRate / 2.0f)) {
    throw Error("features: filterbank range must satisfy 0 <= low_hz < high_hz <= 8000");
  }
  if (o.delta_window < 0) throw Error("features: delta_window must be >= 0");
}

}  // namespace

struct FeatureExtractor::State {
  FeatureOptions options;
  std::vector<float> hamming;
  Eigen::MatrixXf bank, dct;
  Eigen::FFT<float> fft;
  std::vector<float> frame;
  std::vector<std::complex<float>> spectrum;
  Eigen::VectorXf magnitude;

  std::vector<float> pending;   // samples from pending_start on, not yet consumed by every frame
  long pending_start = 0;       // sample index of pending[0]
  long samples_in = 0;
  std::vector<float> cepstra;   // kCepstra per analysed frame
  std::vector<double> log_energy;
  bool finished = false;

  explicit State(const FeatureOptions& o)
      : options(o), hamming(kFrameLength), bank(mel_filterbank(o)), dct(liftered_dct(o)), frame(kFftSize),
        magnitude(kFftSize / 2 + 1) {
    for (int i = 0; i < kFrameLength; ++i) {
      hamming[i] = static_cast<float>(0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * i / (kFrameLength - 1)));
    }
  }

  long frames() const { return static_cast<long>(log_energy.size()); }

  // Frame t = samples [t*kFrameShift, t*kFrameShift + kFrameLength); those past the end of
  // the audio (only at finish) are zeros.
  void analyse_next_frame() {
    const long begin = frames() * kFrameShift;
    double energy = 0.0;  // raw: before pre-emphasis and window, as HTK's RAWENERGY
    for (int i = 0; i < kFftSize; ++i) {
      const long s = begin + i;
      frame[i] = i < kFrameLength && s < samples_in ? pending[static_cast<size_t>(s - pending_start)] : 0.0f;
      energy += static_cast<double>(frame[i]) * frame[i];
    }
    // Pre-emphasis inside the frame, its first sample scaled by 1 - a, exactly as HTK's
    // HCopy and SPTK's mfcc do (so models trained on their features fit ours); filtering
    // the whole signal instead would change the frame's edge sample and nothing better.
    for (int i = kFrameLength - 1; i > 0; --i) frame[i] -= options.pre_emphasis * frame[i - 1];
    frame[0] *= 1.0f - options.pre_emphasis;
    for (int i = 0; i < kFrameLength; ++i) frame[i] *= hamming[i];
    log_energy.push_back(std::log(std::max(energy, 1e-30)));
    fft.fwd(spectrum, frame);
    for (int k = 0; k <= kFftSize / 2; ++k) magnitude[k] = std::abs(spectrum[k]);
    const Eigen::VectorXf log_mel = (bank * magnitude).cwiseMax(kFilterbankFloor).array().log().matrix();
    const Eigen::VectorXf c = dct * log_mel;
    cepstra.insert(cepstra.end(), c.data(), c.data() + kCepstra);
  }

  // Drops the samples no later frame reads, once they are a good part of the buffer.
  void compact() {
    const long keep_from = frames() * kFrameShift;
    const long drop = std::min(keep_from, samples_in) - pending_start;
    if (drop < 16 * kFrameShift) return;
    pending.erase(pending.begin(), pending.begin() + drop);
    pending_start += drop;
  }
};

FeatureExtractor::FeatureExtractor() : FeatureExtractor(FeatureOptions{}) {}
FeatureExtractor::FeatureExtractor(const FeatureOptions& options) {
  check(options);
  state_ = std::make_unique<State>(options);
}
FeatureExtractor::~FeatureExtractor() = default;
FeatureExtractor::FeatureExtractor(FeatureExtractor&&) noexcept = default;
FeatureExtractor& FeatureExtractor::operator=(FeatureExtractor&&) noexcept = default;

long FeatureExtractor::frames_so_far() const { return state_->frames(); }
long FeatureExtractor::samples_so_far() const { return state_->samples_in; }

void FeatureExtractor::push(std::span<const float> samples) {
  State& s = *state_;
  if (s.finished) throw Error("features: push after finish");
  s.pending.insert(s.pending.end(), samples.begin(), samples.end());
  s.samples_in += static_cast<long>(samples.size());
  while (s.frames() * kFrameShift + kFrameLength <= s.samples_in) s.analyse_next_frame();
  s.compact();
}

Eigen::MatrixXf FeatureExtractor::finish() {
  State& s = *state_;
  if (s.finished) throw Error("features: finish called twice");
  s.finished = true;
  const long total = (s.samples_in + kFrameShift - 1) / kFrameShift;
  while (s.frames() < total) s.analyse_next_frame();
  const auto frames = static_cast<Eigen::Index>(total);
  Eigen::MatrixXf out(frames, kFeatureDim);
  if (frames == 0) return out;

  const Eigen::MatrixXf cepstra =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(s.cepstra.data(), frames,
                                                                                              kCepstra);
  const Eigen::VectorXd log_energy = Eigen::Map<const Eigen::VectorXd>(s.log_energy.data(), frames);
  const double floor = log_energy.maxCoeff() - kEnergyFloorDb / 10.0 * std::log(10.0);
  const Eigen::MatrixXf energy_column = log_energy.cwiseMax(floor).cast<float>();

  const FeatureOptions& o = s.options;
  out.leftCols(kCepstra) = cepstra;
  if (o.mean_normalise) out.leftCols(kCepstra).rowwise() -= cepstra.colwise().mean();
  out.middleCols(kCepstra, kCepstra) = regression_deltas(cepstra, o.delta_window);
  out.col(2 * kCepstra) = regression_deltas(energy_column, o.delta_window).col(0);
  return out;
}

Eigen::MatrixXf compute_features(std::span<const float> samples) { return compute_features(samples, FeatureOptions{}); }

Eigen::MatrixXf compute_features(std::span<const float> samples, const FeatureOptions& o) {
  FeatureExtractor extractor(o);
  extractor.push(samples);
  return extractor.finish();
}

RecordingFeatures read_features(const std::filesystem::path& path, const FeatureOptions& options) {
  FeatureExtractor extractor(options);
  SpeechReader reader(path);
  std::vector<float> block;
  while (reader.read(block)) extractor.push(block);
  const double seconds = static_cast<double>(extractor.samples_so_far()) / kSampleRate;
  return {extractor.finish(), seconds};
}

double frame_time(int t) {
  return (static_cast<double>(t) * kFrameShift + kFrameLength / 2.0) / kSampleRate;
}

int frame_at_time(double seconds) {
  const double t = std::round((seconds - frame_time(0)) * kSampleRate / kFrameShift);
  return t < 0.0 ? 0 : static_cast<int>(t);
}

}  // namespace speechface::audio
