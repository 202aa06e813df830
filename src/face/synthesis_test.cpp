#include "face/synthesis.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/error.h"

namespace speechface::face {
namespace {

TEST(Synthesis, MethodNamesRoundTrip) {
  for (Method m : all_methods()) EXPECT_EQ(parse_method(to_string(m)), m);
  EXPECT_STREQ(to_string(Method::psv_mlpg), "psv-mlpg");
  EXPECT_THROW(parse_method("hmm-v"), Error);
}

// The reference: W' P W c = W' P mu solved densely, with W built row by row from the windows.
Eigen::VectorXd dense_mlpg(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& var, int q, int k) {
  const Eigen::Index n = mean.rows();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(3 * n, n);
  Eigen::VectorXd mu(3 * n), p(3 * n);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Index prev = std::max<Eigen::Index>(t - 1, 0), next = std::min<Eigen::Index>(t + 1, n - 1);
    w(3 * t, t) = 1;
    w(3 * t + 1, prev) += -0.5;
    w(3 * t + 1, next) += 0.5;
    w(3 * t + 2, prev) += 1;
    w(3 * t + 2, t) += -2;
    w(3 * t + 2, next) += 1;
    for (int d = 0; d < 3; ++d) {
      mu(3 * t + d) = mean(t, d * k + q);
      p(3 * t + d) = 1.0 / var(t, d * k + q);
    }
  }
  const Eigen::MatrixXd a = w.transpose() * p.asDiagonal() * w;
  return a.ldlt().solve(w.transpose() * p.asDiagonal() * mu);
}

TEST(Synthesis, MlpgMatchesADenseSolve) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  const int n = 37, k = 2;
  Eigen::MatrixXd mean(n, 3 * k), var(n, 3 * k);
  for (int t = 0; t < n; ++t)
    for (int d = 0; d < 3 * k; ++d) {
      mean(t, d) = u(rng) - 1.0;
      var(t, d) = u(rng);
    }
  const Eigen::MatrixXd c = mlpg(mean, var);
  for (int q = 0; q < k; ++q) EXPECT_LT((c.col(q) - dense_mlpg(mean, var, q, k)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Synthesis, MlpgKeepsAConsistentTrajectoryAndSmoothsASteps) {
  // Consistent statistics (a ramp and its true deltas) come back exactly.
  const int n = 20;
  Eigen::MatrixXd mean(n, 3), var = Eigen::MatrixXd::Ones(n, 3);
  Eigen::MatrixXd ramp(n, 1);
  for (int t = 0; t < n; ++t) ramp(t, 0) = 0.3 * t;
  Eigen::MatrixXd dyn(n, 3);
  dyn.col(0) = ramp.col(0);
  for (int t = 0; t < n; ++t) {
    dyn(t, 1) = 0.5 * (ramp(std::min(t + 1, n - 1), 0) - ramp(std::max(t - 1, 0), 0));
    dyn(t, 2) = ramp(std::min(t + 1, n - 1), 0) - 2 * ramp(t, 0) + ramp(std::max(t - 1, 0), 0);
  }
  EXPECT_LT((mlpg(dyn, var) - ramp).cwiseAbs().maxCoeff(), 1e-9);

  // A step in the static means with zero-delta means: a smooth monotone transition.
  mean.setZero();
  mean.block(n / 2, 0, n / 2, 1).setOnes();
  var.col(0).setConstant(0.5);
  var.col(1).setConstant(0.01);
  var.col(2).setConstant(0.01);
  const Eigen::VectorXd c = mlpg(mean, var).col(0);
  for (int t = 1; t < n; ++t) EXPECT_GE(c(t), c(t - 1) - 1e-9);
  EXPECT_GT(c(n / 2 - 1), 0.1);  // the transition has started before the step
  EXPECT_LT(c(n / 2), 0.9);
  EXPECT_THROW(mlpg(mean, Eigen::MatrixXd::Zero(n, 3)), Error);
}

}  // namespace
}  // namespace speechface::face
