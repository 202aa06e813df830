// Random numbers that are the same on every platform: the standard fixes mt19937_64's
// output sequence exactly but not its distributions' algorithms, so uniforms and
// exponentials are made here. For seeded animation (blinks, gaze, brows) that must give
// the same frames everywhere.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace speechface {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double exponential(double mean) { return -mean * std::log1p(-uniform()); }
  double symmetric(double range) { return range * (2.0 * uniform() - 1.0); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace speechface
