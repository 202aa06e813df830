#include "arkit/shape_solve.h"

#include <gtest/gtest.h>

#include <random>
#include "testing.h"

namespace speechface::arkit {
namespace {

// A random basis of `shapes` columns over `points` xyz points, and weights in [0, 1].
Eigen::MatrixXd random_basis(int points, int shapes, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd A(3 * points, shapes);
  for (long i = 0; i < A.size(); ++i) A.data()[i] = n(random);
  return A;
}

TEST(ShapeSolve, RecoversKnownWeightsWithoutPriors) {
  const Eigen::MatrixXd A = random_basis(40, 6, 1);
  Eigen::MatrixXd x(6, 3);
  x << 0.0, 0.5, 1.0, 0.2, 0.0, 0.9, 0.7, 0.3, 0.0, 1.0, 0.1, 0.4, 0.0, 0.0, 0.6, 0.35, 0.8, 0.05;
  const ShapeSolver solver(A, {});
  const Eigen::MatrixXd got = solver.solve(A * x, {});
  EXPECT_LT((got - x).cwiseAbs().maxCoeff(), 1e-4) << got;
}

TEST(ShapeSolve, KeepsEveryWeightWithinZeroAndOne) {
  const Eigen::MatrixXd A = random_basis(30, 5, 2);
  Eigen::VectorXd x(5);
  x << 2.0, -1.0, 0.5, 3.0, -0.5;  // outside the box: the solve must clamp, not follow
  const Eigen::MatrixXd got = ShapeSolver(A, {}).solve(A * x, {});
  EXPECT_GE(got.minCoeff(), 0.0);
  EXPECT_LE(got.maxCoeff(), 1.0);
  EXPECT_NEAR(got(0, 0), 1.0, 1e-9);  // pushed against the bound it exceeds
}

// A per-frame upper bound holds its weight (the lips' opening bound of solve_arkit) and the
// other weights take up what they can of the fit.
TEST(ShapeSolve, APerFrameUpperBoundHoldsItsWeight) {
  const Eigen::MatrixXd A = random_basis(30, 3, 5);
  Eigen::VectorXd x(3);
  x << 0.8, 0.3, 0.5;
  Eigen::MatrixXd targets(A.rows(), 2);
  targets.col(0) = A * x, targets.col(1) = A * x;
  Eigen::MatrixXd upper = Eigen::MatrixXd::Ones(3, 2);
  upper(0, 1) = 0.2;  // frame 1: shape 0 at most 0.2
  const Eigen::MatrixXd got = ShapeSolver(A, {}).solve(targets, {}, {}, upper);
  EXPECT_NEAR(got(0, 0), 0.8, 1e-5) << "frame 0 is free";
  EXPECT_NEAR(got(0, 1), 0.2, 1e-9) << "pushed against its bound";
  EXPECT_GT(std::abs(got(1, 1) - 0.3) + std::abs(got(2, 1) - 0.5), 1e-3) << "the others moved to make up for it";
  EXPECT_NE(speechface::testing::error_message([&] { ShapeSolver(A, {}).solve(targets, {}, {}, Eigen::MatrixXd::Ones(3, 1)); })
                .find("upper bound"),
            std::string::npos);
}

TEST(ShapeSolve, TheSymmetryPriorPullsPairsTogether) {
  const Eigen::MatrixXd A = random_basis(30, 4, 3);
  Eigen::VectorXd x(4);
  x << 0.9, 0.1, 0.5, 0.5;  // columns 0 and 1 a pair, asymmetric in the data
  const ShapeSolver solver(A, {{0, 1}});
  const Eigen::MatrixXd free = solver.solve(A * x, {});
  const Eigen::MatrixXd tied = solver.solve(A * x, SolvePriors{0, 0, 100.0, 0});
  EXPECT_NEAR(free(0, 0) - free(1, 0), 0.8, 1e-4);
  EXPECT_LT(std::abs(tied(0, 0) - tied(1, 0)), 0.05);
}

TEST(ShapeSolve, SparsityAndTemporalPriorsDoWhatTheySay) {
  const Eigen::MatrixXd A = random_basis(30, 4, 4);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 9);
  for (int t = 0; t < 9; ++t) x(0, t) = t % 2 ? 0.8 : 0.2;  // a flicker frame to frame
  x.row(2).setConstant(0.02);                                  // a trace of a shape
  const ShapeSolver solver(A, {});
  const Eigen::MatrixXd sparse = solver.solve(A * x, SolvePriors{0, 0.05, 0, 0});
  EXPECT_EQ(sparse(2, 4), 0.0);  // the L1 prior drops the trace
  const Eigen::MatrixXd smooth = solver.solve(A * x, SolvePriors{0, 0, 0, 10.0});
  double flicker = 0.0, smoothed = 0.0;
  for (int t = 1; t < 9; ++t) flicker += std::abs(x(0, t) - x(0, t - 1)), smoothed += std::abs(smooth(0, t) - smooth(0, t - 1));
  EXPECT_LT(smoothed, 0.25 * flicker);
}

TEST(ShapeSolve, CrossValidationPrefersAPriorWhenTheBasisIsNearlyDegenerate) {
  // Two near-identical columns: without a prior their weights trade off wildly on noise, and
  // the held-out points pay for it.
  Eigen::MatrixXd A = random_basis(60, 4, 5);
  std::mt19937 random(6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (long r = 0; r < A.rows(); ++r) A(r, 1) = A(r, 0) + 0.01 * n(random);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(4, 20, 0.4);
  Eigen::MatrixXd b = A * x;
  for (long i = 0; i < b.size(); ++i) b.data()[i] += 0.3 * n(random);
  const PriorChoice choice = choose_priors_by_cross_validation(ShapeSolver(A, {}), b);
  EXPECT_LE(choice.held_out_rms, choice.unregularised_rms);
  EXPECT_GT(choice.priors.l2 + choice.priors.l1 + choice.priors.symmetry, 0.0);
}

}  // namespace
}  // namespace speechface::arkit
