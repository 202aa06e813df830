// Blendshape weights from target displacements: a bounded least squares over a whole
// sequence, with the priors a retargeting solve needs (Audio2Face's set):
//   min over 0 <= x_t <= 1   sum_t 1/2 |A x_t - b_t|^2          the fit, in the data's units
//                          + l2/2 |x_t|^2 + l1 sum_s x_ts       size and sparsity
//                          + symmetry/2 sum_pairs (x_tL - x_tR)^2
//                          + temporal/2 |x_t - x_t-1|^2           smoothness between frames
// The prior weights are relative to the mean diagonal of A'A, so one setting means the same
// for a basis in mm or in metres. Solved by projected Gauss-Seidel (cyclic coordinate
// descent with clamping), which converges for this strictly convex box-constrained problem.
#pragma once
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace speechface::arkit {

struct SolvePriors {
  double l2 = 0.0, l1 = 0.0, symmetry = 0.0, temporal = 0.0;
};

class ShapeSolver {
 public:
  // basis: one column per shape (rows: stacked xyz of the fitted points); pairs: columns
  // that mirror each other (symmetry prior).
  ShapeSolver(const Eigen::MatrixXd& basis, std::vector<std::pair<int, int>> pairs);

  int shapes() const { return static_cast<int>(gram_.rows()); }
  int rows() const { return static_cast<int>(basis_.rows()); }

  // targets: one column per frame (rows as the basis). frame_weight (optional, one per
  // frame): how much each frame's data counts (0: only the priors hold it, used to test the
  // temporal prior by leaving frames out). upper (optional, shapes x frames, each in [0, 1]):
  // a tighter bound per weight and frame. Returns shapes x frames, every value in [0, 1].
  Eigen::MatrixXd solve(const Eigen::MatrixXd& targets, const SolvePriors& priors,
                        const Eigen::VectorXd& frame_weight = {}, const Eigen::MatrixXd& upper = {}) const;

  // The same from A'b directly (rows as shapes), for callers that fit subsets of rows.
  Eigen::MatrixXd solve_normal(const Eigen::MatrixXd& gram, const Eigen::MatrixXd& rhs, const SolvePriors& priors,
                               const Eigen::VectorXd& frame_weight = {}, const Eigen::MatrixXd& upper = {}) const;

  const Eigen::MatrixXd& basis() const { return basis_; }
  const Eigen::MatrixXd& gram() const { return gram_; }

 private:
  Eigen::MatrixXd basis_, gram_;
  std::vector<std::pair<int, int>> pairs_;
};

// The priors a basis should use, each chosen by a measured criterion on `samples` (targets
// the basis must reproduce, one column each, drawn from the training data's range):
// l2, l1 and symmetry by K-fold cross-validation over the fitted points (fit the weights on
// the other folds' rows, score the held-out rows' error); `temporal` is left 0 here
// (choose_temporal_prior). Grid and scores are returned for the report.
struct PriorChoice {
  SolvePriors priors;
  double held_out_rms = 0.0;       // of the chosen setting, in the data's units
  double unregularised_rms = 0.0;  // of all priors 0, same folds
  int folds = 0;
};
PriorChoice choose_priors_by_cross_validation(const ShapeSolver& solver, const Eigen::MatrixXd& samples, int folds = 5);

// The temporal prior for a sequence: leave every other frame's data out, solve, and score
// how well the held-out frames' targets are reproduced; the setting with the lowest error
// on the held-out frames (the smoothing the sequence's own motion supports at its rate).
double choose_temporal_prior(const ShapeSolver& solver, const Eigen::MatrixXd& targets, SolvePriors priors);

}  // namespace speechface::arkit
