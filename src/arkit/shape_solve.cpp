#include "arkit/shape_solve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/parallel.h"

namespace speechface::arkit {

ShapeSolver::ShapeSolver(const Eigen::MatrixXd& basis, std::vector<std::pair<int, int>> pairs)
    : basis_(basis), gram_(basis.transpose() * basis), pairs_(std::move(pairs)) {
  for (const auto& [a, b] : pairs_)
    if (a < 0 || b < 0 || a >= shapes() || b >= shapes() || a == b) throw Error("shape solve: a symmetry pair names no shape");
}

Eigen::MatrixXd ShapeSolver::solve(const Eigen::MatrixXd& targets, const SolvePriors& priors,
                                   const Eigen::VectorXd& frame_weight, const Eigen::MatrixXd& upper) const {
  if (targets.rows() != basis_.rows()) throw Error("shape solve: targets and basis differ in rows");
  return solve_normal(gram_, basis_.transpose() * targets, priors, frame_weight, upper);
}

Eigen::MatrixXd ShapeSolver::solve_normal(const Eigen::MatrixXd& gram, const Eigen::MatrixXd& rhs,
                                          const SolvePriors& priors, const Eigen::VectorXd& frame_weight,
                                          const Eigen::MatrixXd& upper) const {
  const int S = static_cast<int>(gram.rows());
  const int F = static_cast<int>(rhs.cols());
  if (gram.cols() != S || rhs.rows() != S) throw Error("shape solve: normal equations of the wrong size");
  if (frame_weight.size() != 0 && frame_weight.size() != F) throw Error("shape solve: one frame weight per frame");
  if (upper.size() != 0 && (upper.rows() != S || upper.cols() != F)) throw Error("shape solve: one upper bound per weight and frame");
  // The priors' scale: the mean diagonal of the full basis's A'A (one unit of weight moves
  // the points by about this much squared).
  const double scale = std::max(gram_.diagonal().mean(), std::numeric_limits<double>::min());
  const double l2 = priors.l2 * scale, l1 = priors.l1 * scale, mu = priors.symmetry * scale,
               tau = priors.temporal * scale;
  // Q = w_t A'A + l2 I + mu L (L: the pairs' Laplacian), per frame up to the data weight.
  Eigen::MatrixXd pair_laplacian = Eigen::MatrixXd::Zero(S, S);
  for (const auto& [a, b] : pairs_) {
    pair_laplacian(a, a) += 1.0, pair_laplacian(b, b) += 1.0;
    pair_laplacian(a, b) -= 1.0, pair_laplacian(b, a) -= 1.0;
  }
  // Q = w A'A + l2 I + mu L per frame data weight w (0 or 1 in practice: one matrix each).
  const Eigen::MatrixXd prior_part = l2 * Eigen::MatrixXd::Identity(S, S) + mu * pair_laplacian;
  std::vector<double> weights_seen;
  std::vector<Eigen::MatrixXd> quadratic;
  std::vector<int> frame_matrix(static_cast<size_t>(F));
  for (int t = 0; t < F; ++t) {
    const double w = frame_weight.size() ? frame_weight[t] : 1.0;
    auto it = std::find(weights_seen.begin(), weights_seen.end(), w);
    if (it == weights_seen.end()) {
      weights_seen.push_back(w);
      quadratic.push_back(w * gram + prior_part);
      it = weights_seen.end() - 1;
    }
    frame_matrix[static_cast<size_t>(t)] = static_cast<int>(it - weights_seen.begin());
  }
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(S, F);
  constexpr int kMaxSweeps = 400;
  constexpr double kTolerance = 1e-6;  // largest weight change in a sweep: far below what shows
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    double largest_change = 0.0;
    for (int t = 0; t < F; ++t) {
      const Eigen::MatrixXd& Q = quadratic[static_cast<size_t>(frame_matrix[static_cast<size_t>(t)])];
      const double w = weights_seen[static_cast<size_t>(frame_matrix[static_cast<size_t>(t)])];
      for (int s = 0; s < S; ++s) {
        const double old = x(s, t);
        // Q is symmetric: its column s dotted with x_t is row s of Q x_t.
        double numerator = w * rhs(s, t) - l1 - Q.col(s).dot(x.col(t)) + Q(s, s) * old;
        double denominator = Q(s, s);
        if (tau > 0.0) {
          if (t > 0) numerator += tau * x(s, t - 1), denominator += tau;
          if (t + 1 < F) numerator += tau * x(s, t + 1), denominator += tau;
        }
        // A shape that moves none of the points and has no prior holding it stays at 0.
        const double hi = upper.size() ? std::clamp(upper(s, t), 0.0, 1.0) : 1.0;
        const double value = denominator > 1e-12 * scale ? std::clamp(numerator / denominator, 0.0, hi) + 0.0 : 0.0;  // +0: never -0
        largest_change = std::max(largest_change, std::abs(value - old));
        x(s, t) = value;
      }
    }
    if (largest_change < kTolerance) break;
  }
  return x;
}

namespace {

// The folds' normal equations, formed once for the whole grid: point folds are every
// folds-th point (xyz rows together), so each fold spreads over the whole face. The held-out
// error |A x - b|^2 = x'Gx - 2x'c + |b|^2 needs only the held-out rows' G, c and |b|^2.
struct Fold {
  Eigen::MatrixXd train_gram, train_rhs, test_gram, test_rhs;
  Eigen::VectorXd test_b_squared;  // per sample
  long test_values = 0;
};

std::vector<Fold> make_folds(const ShapeSolver& solver, const Eigen::MatrixXd& samples, int folds) {
  const Eigen::MatrixXd& A = solver.basis();
  const int points = static_cast<int>(A.rows() / 3);
  std::vector<Fold> out(static_cast<size_t>(folds));
  for (int fold = 0; fold < folds; ++fold) {
    Fold& f = out[static_cast<size_t>(fold)];
    f.train_gram = Eigen::MatrixXd::Zero(A.cols(), A.cols());
    f.test_gram = f.train_gram;
    f.train_rhs = Eigen::MatrixXd::Zero(A.cols(), samples.cols());
    f.test_rhs = f.train_rhs;
    f.test_b_squared = Eigen::VectorXd::Zero(samples.cols());
    for (int p = 0; p < points; ++p) {
      const auto a = A.middleRows(3 * p, 3);
      const auto b = samples.middleRows(3 * p, 3);
      if (p % folds == fold) {
        f.test_gram += a.transpose() * a, f.test_rhs += a.transpose() * b;
        f.test_b_squared += b.colwise().squaredNorm().transpose();
        f.test_values += 3 * samples.cols();
      } else {
        f.train_gram += a.transpose() * a, f.train_rhs += a.transpose() * b;
      }
    }
  }
  return out;
}

double held_out_rms(const ShapeSolver& solver, const std::vector<Fold>& folds, const SolvePriors& priors) {
  double squared = 0.0;
  long count = 0;
  for (const Fold& f : folds) {
    const Eigen::MatrixXd x = solver.solve_normal(f.train_gram, f.train_rhs, priors);
    for (long t = 0; t < x.cols(); ++t)
      squared += x.col(t).dot(f.test_gram * x.col(t)) - 2.0 * x.col(t).dot(f.test_rhs.col(t)) + f.test_b_squared[t];
    count += f.test_values;
  }
  return count ? std::sqrt(std::max(squared, 0.0) / static_cast<double>(count)) : 0.0;
}

}  // namespace

PriorChoice choose_priors_by_cross_validation(const ShapeSolver& solver, const Eigen::MatrixXd& samples, int folds) {
  if (samples.rows() != solver.rows() || samples.cols() == 0) throw Error("prior choice: no samples of the basis's rows");
  PriorChoice choice;
  choice.folds = folds;
  const std::vector<Fold> fold_data = make_folds(solver, samples, folds);
  choice.unregularised_rms = held_out_rms(solver, fold_data, {});
  choice.held_out_rms = choice.unregularised_rms;
  // Decades around the scale where a prior starts to matter (1 = as strong as one shape's fit).
  std::vector<SolvePriors> grid;
  for (double l2 : {0.0, 1e-4, 1e-3, 1e-2, 1e-1})
    for (double l1 : {0.0, 1e-4, 1e-3, 1e-2})
      for (double symmetry : {0.0, 1e-2, 1e-1, 1.0}) grid.push_back({l2, l1, symmetry, 0.0});
  std::vector<double> error(grid.size());
  parallel_for(grid.size(), 0, [&](size_t i) { error[i] = held_out_rms(solver, fold_data, grid[i]); });
  for (size_t i = 0; i < grid.size(); ++i)
    // Ties (within 0.1 %) go to the stronger prior, later in the grid: the simpler weights,
    // which carry over better to a rig whose shapes differ from these.
    if (error[i] < choice.held_out_rms * 1.001) {
      choice.held_out_rms = std::min(error[i], choice.held_out_rms);
      choice.priors = grid[i];
    }
  return choice;
}

double choose_temporal_prior(const ShapeSolver& solver, const Eigen::MatrixXd& targets, SolvePriors priors) {
  const int F = static_cast<int>(targets.cols());
  if (F < 4) return 0.0;
  Eigen::VectorXd even(F);
  for (int t = 0; t < F; ++t) even[t] = t % 2 == 0 ? 1.0 : 0.0;
  const Eigen::MatrixXd rhs = solver.basis().transpose() * targets;
  double best = std::numeric_limits<double>::infinity(), best_tau = 0.0;
  for (double tau : {1e-3, 1e-2, 1e-1, 1.0, 10.0}) {
    priors.temporal = tau;
    const Eigen::MatrixXd x = solver.solve_normal(solver.gram(), rhs, priors, even);
    double squared = 0.0;
    for (int t = 1; t < F; t += 2) squared += (solver.basis() * x.col(t) - targets.col(t)).squaredNorm();
    if (squared < best) best = squared, best_tau = tau;
  }
  // The setting that interpolates the held-out frames best is a ceiling: on the full data the
  // same strength smooths no more than the motion itself does between neighbouring frames.
  return best_tau;
}

}  // namespace speechface::arkit
