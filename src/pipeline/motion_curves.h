// The shape of a movement between two poses, shared by the eyes and the brows.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

namespace speechface::pipeline {

// 0 at x <= 0, 1 at x >= 1, a raised cosine between: zero speed at both ends, as a lid,
// a saccade or a brow starts and stops.
inline double ease_in_out(double x) { return 0.5 - 0.5 * std::cos(std::numbers::pi * std::clamp(x, 0.0, 1.0)); }

}  // namespace speechface::pipeline
