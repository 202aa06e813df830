#include "face/mlpg.h"

#include <algorithm>

#include "core/error.h"

namespace speechface::face {

namespace {
// The windows of dynamic_features(): offsets -1, 0, +1, edge frames repeated, so a window
// reaching past an end adds its coefficient to the edge frame, as training did.
constexpr double kWindows[3][3] = {{0, 1, 0}, {-0.5, 0, 0.5}, {1, -2, 1}};

// The frames a window centred on t touches, folded at the edges: t-1, t, t+1.
void window_frames(Eigen::Index t, Eigen::Index n, std::size_t (&at)[3]) {
  for (int o = 0; o < 3; ++o) at[o] = static_cast<std::size_t>(std::clamp<Eigen::Index>(t + o - 1, 0, n - 1));
}
}  // namespace

MlpgSystem::MlpgSystem(const Eigen::MatrixXd& precision) : precision_(precision) {
  if (precision.cols() != 3) throw Error("MLPG: expected 3 precisions per frame");
  if (!precision.allFinite() || (precision.array() <= 0).any())
    throw Error("MLPG: variances must be positive and finite");
  const Eigen::Index n = precision.rows();
  const auto size = static_cast<std::size_t>(n);
  std::vector<double> d0(size, 0.0), d1(size, 0.0), d2(size, 0.0);
  for (Eigen::Index t = 0; t < n; ++t) {
    std::size_t at[3];
    window_frames(t, n, at);
    for (int w = 0; w < 3; ++w)
      for (int a = 0; a < 3; ++a) {
        if (kWindows[w][a] == 0) continue;
        for (int b = 0; b < 3; ++b) {
          if (kWindows[w][b] == 0 || at[b] < at[a]) continue;  // upper triangle; the lower mirrors it
          const double v = precision(t, w) * kWindows[w][a] * kWindows[w][b];
          (at[b] == at[a] ? d0[at[a]] : at[b] == at[a] + 1 ? d1[at[a]] : d2[at[a]]) += v;
        }
      }
  }
  l1_.assign(size, 0.0), l2_.assign(size, 0.0), diag_.assign(size, 0.0);
  for (std::size_t i = 0; i < size; ++i) {
    double di = d0[i];
    if (i >= 1) di -= l1_[i - 1] * l1_[i - 1] * diag_[i - 1];
    if (i >= 2) di -= l2_[i - 2] * l2_[i - 2] * diag_[i - 2];
    if (!(di > 0.0)) throw Error("MLPG: the banded system is not positive definite");
    diag_[i] = di;
    l1_[i] = (d1[i] - (i >= 1 ? l2_[i - 1] * l1_[i - 1] * diag_[i - 1] : 0.0)) / di;
    l2_[i] = d2[i] / di;
  }
}

void MlpgSystem::add_mean(Eigen::Index t, int window, double scale, Eigen::VectorXd& rhs) const {
  std::size_t at[3];
  window_frames(t, frames(), at);
  const double p = scale * precision_(t, window);
  for (int a = 0; a < 3; ++a)
    if (kWindows[window][a] != 0) rhs[static_cast<Eigen::Index>(at[a])] += p * kWindows[window][a];
}

Eigen::VectorXd MlpgSystem::weighted_means(const Eigen::MatrixXd& mean) const {
  if (mean.rows() != frames() || mean.cols() != 3) throw Error("MLPG: expected frames x 3 means");
  if (!mean.allFinite()) throw Error("MLPG: means must be finite");
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(frames());
  for (Eigen::Index t = 0; t < frames(); ++t)
    for (int w = 0; w < 3; ++w) add_mean(t, w, mean(t, w), rhs);
  return rhs;
}

Eigen::VectorXd MlpgSystem::solve(Eigen::VectorXd x) const {
  const std::size_t size = diag_.size();
  if (static_cast<std::size_t>(x.size()) != size) throw Error("MLPG: right-hand side of the wrong length");
  for (std::size_t i = 0; i < size; ++i) {  // L y = rhs
    if (i >= 1) x[static_cast<Eigen::Index>(i)] -= l1_[i - 1] * x[static_cast<Eigen::Index>(i - 1)];
    if (i >= 2) x[static_cast<Eigen::Index>(i)] -= l2_[i - 2] * x[static_cast<Eigen::Index>(i - 2)];
  }
  for (std::size_t i = 0; i < size; ++i) x[static_cast<Eigen::Index>(i)] /= diag_[i];  // D z = y
  for (std::size_t i = size; i-- > 0;) {                                                // L' c = z
    if (i + 1 < size) x[static_cast<Eigen::Index>(i)] -= l1_[i] * x[static_cast<Eigen::Index>(i + 1)];
    if (i + 2 < size) x[static_cast<Eigen::Index>(i)] -= l2_[i] * x[static_cast<Eigen::Index>(i + 2)];
  }
  return x;
}

}  // namespace speechface::face
