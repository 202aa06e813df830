// The generator's random numbers: SplitMix64 and our own uniform / normal transforms,
// so a seed gives the same corpus on every compiler and standard library (the
// distributions of <random> are implementation-defined). Internal to the corpus module.
#pragma once
#include <cmath>
#include <cstdint>

namespace speechface::corpus::detail {

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  // An independent stream for `stream` (an utterance index, a purpose) from one seed.
  Rng(uint64_t seed, uint64_t stream) : state_(seed ^ (0x9E3779B97F4A7C15ull * (stream + 1))) { next(); }

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniform_int(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1));
  }
  double normal() {  // Box-Muller; one value per call keeps the stream simple
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // Normal with standard deviation `sigma`, redrawn until within +-limit.
  double truncated_normal(double sigma, double limit) {
    for (;;) {
      const double v = sigma * normal();
      if (std::abs(v) <= limit) return v;
    }
  }

 private:
  uint64_t state_;
};

}  // namespace speechface::corpus::detail
