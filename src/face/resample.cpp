#include "face/resample.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace speechface::face {

Eigen::MatrixXd resample(const Eigen::MatrixXd& frames, double in_rate, double out_rate,
                         const ResampleOptions& options) {
  if (!(in_rate > 0) || !(out_rate > 0) || !std::isfinite(in_rate) || !std::isfinite(out_rate))
    throw Error("resample: frame rates must be positive, got " + std::to_string(in_rate) + " -> " +
                std::to_string(out_rate));
  if (!(options.cutoff_fraction > 0 && options.cutoff_fraction <= 1) || options.lobes < 1)
    throw Error("resample: cutoff_fraction must be in (0, 1] and lobes >= 1");
  const Eigen::Index n = frames.rows();
  if (n == 0) return Eigen::MatrixXd(0, frames.cols());
  if (!std::isfinite(options.output_start_s)) throw Error("resample: output_start_s must be finite");
  const bool same_grid = in_rate == out_rate && options.output_start_s == 0;
  if (same_grid && (options.output_frames < 0 || options.output_frames == n)) return frames;  // nothing can alias

  const double last_input_s = static_cast<double>(n - 1) / in_rate;
  const Eigen::Index n_out =
      options.output_frames >= 0
          ? options.output_frames
          : std::max<Eigen::Index>(0, static_cast<Eigen::Index>(std::floor((last_input_s - options.output_start_s) * out_rate + 1e-9)) + 1);
  const double cutoff_hz = options.cutoff_fraction * 0.5 * std::min(in_rate, out_rate);
  const double half_width_s = options.lobes / (2.0 * cutoff_hz);  // kernel reaches `lobes` zero crossings
  const double half_width = half_width_s * in_rate;                // in input frames
  constexpr double pi = std::numbers::pi;

  // Beyond the ends the track continues by point reflection (2 x[0] - x[-i]): a constant or a
  // straight line continues exactly, so the ends are not pulled toward the inside.
  auto sample = [&](Eigen::Index i) -> Eigen::RowVectorXd {
    if (i < 0) return 2.0 * frames.row(0) - frames.row(std::min(-i, n - 1));
    if (i >= n) return 2.0 * frames.row(n - 1) - frames.row(std::max<Eigen::Index>(2 * (n - 1) - i, 0));
    return frames.row(i);
  };
  Eigen::MatrixXd out(n_out, frames.cols());
  for (Eigen::Index j = 0; j < n_out; ++j) {
    // In input frames; an output time outside the input holds the edge value.
    const double time_s = std::clamp(options.output_start_s + static_cast<double>(j) / out_rate, 0.0, last_input_s);
    const double centre = time_s * in_rate;
    const Eigen::Index first = static_cast<Eigen::Index>(std::ceil(centre - half_width));
    const Eigen::Index last = static_cast<Eigen::Index>(std::floor(centre + half_width));
    Eigen::RowVectorXd acc = Eigen::RowVectorXd::Zero(frames.cols());
    double weight_sum = 0;
    for (Eigen::Index i = first; i <= last; ++i) {
      const double dt = (static_cast<double>(i) - centre) / in_rate;  // seconds
      const double x = 2.0 * cutoff_hz * dt;
      const double sinc = x == 0 ? 1.0 : std::sin(pi * x) / (pi * x);
      const double u = dt / half_width_s;  // -1 .. 1
      const double blackman = 0.42 + 0.5 * std::cos(pi * u) + 0.08 * std::cos(2 * pi * u);
      const double w = sinc * blackman;
      acc += w * sample(i);
      weight_sum += w;
    }
    out.row(j) = acc / weight_sum;  // exactly unit gain at DC
  }
  return out;
}

}  // namespace speechface::face
