#include "audio/pitch.h"

#include <algorithm>
#include <cmath>

#include "audio/audio.h"
#include "audio/features.h"

namespace speechface::audio {

std::vector<double> track_pitch(std::span<const float> samples, const PitchOptions& o) {
  const long n = static_cast<long>(samples.size());
  const long frames = (n + kFrameShift - 1) / kFrameShift;
  std::vector<double> f0(static_cast<std::size_t>(frames), 0.0);
  const int max_lag = static_cast<int>(std::ceil(kSampleRate / o.min_hz));
  const int min_lag = static_cast<int>(std::floor(kSampleRate / o.max_hz));
  // The difference function sums over one window of the longest period plus a margin, so
  // even the lowest voice has two periods inside it.
  const int window = max_lag + kFrameShift;
  auto sample = [&](long i) { return i >= 0 && i < n ? samples[static_cast<std::size_t>(i)] : 0.0f; };

  std::vector<double> energy(static_cast<std::size_t>(frames), 0.0);
  double loudest = 0;
  for (long t = 0; t < frames; ++t) {
    const long centre = t * kFrameShift + kFrameLength / 2;
    double e = 0;
    for (long i = centre - window / 2; i < centre + window / 2; ++i) e += static_cast<double>(sample(i)) * sample(i);
    energy[static_cast<std::size_t>(t)] = e;
    loudest = std::max(loudest, e);
  }
  const double quiet = loudest * std::pow(10.0, -o.silence_db / 10.0);

  std::vector<double> d(static_cast<std::size_t>(max_lag + 2), 0.0);
  for (long t = 0; t < frames; ++t) {
    if (!(energy[static_cast<std::size_t>(t)] > quiet)) continue;
    const long start = t * kFrameShift + kFrameLength / 2 - window / 2;
    // d(tau) = sum (x_j - x_{j+tau})^2, then normalised by its running mean (YIN steps 2-3).
    double running = 0;
    int best = -1;
    for (int tau = 1; tau <= max_lag + 1; ++tau) {
      double sum = 0;
      for (long j = start; j < start + window; ++j) {
        const double diff = static_cast<double>(sample(j)) - sample(j + tau);
        sum += diff * diff;
      }
      running += sum;
      d[static_cast<std::size_t>(tau)] = running > 0 ? sum * tau / running : 1.0;
    }
    for (int tau = min_lag; tau <= max_lag; ++tau) {
      if (d[static_cast<std::size_t>(tau)] < o.threshold) {
        while (tau + 1 <= max_lag && d[static_cast<std::size_t>(tau + 1)] < d[static_cast<std::size_t>(tau)]) ++tau;
        best = tau;
        break;
      }
    }
    if (best < 0) continue;  // no clear period: unvoiced
    // Parabolic interpolation of the dip (YIN step 5) for a period finer than a sample.
    const double a = d[static_cast<std::size_t>(best - 1)], b = d[static_cast<std::size_t>(best)],
                 c = d[static_cast<std::size_t>(best + 1)];
    const double denominator = a - 2 * b + c;
    const double shift = denominator > 0 ? std::clamp(0.5 * (a - c) / denominator, -0.5, 0.5) : 0.0;
    f0[static_cast<std::size_t>(t)] = kSampleRate / (best + shift);
  }
  return f0;
}

}  // namespace speechface::audio
