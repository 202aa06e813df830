#include "hmm/gmm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace speechface::hmm {
namespace {

Gaussian make(std::initializer_list<double> mean, std::initializer_list<double> var) {
  Gaussian g;
  g.mean = Eigen::Map<const Eigen::VectorXd>(std::data(mean), static_cast<Eigen::Index>(mean.size()));
  g.variance = Eigen::Map<const Eigen::VectorXd>(std::data(var), static_cast<Eigen::Index>(var.size()));
  g.update_gconst();
  return g;
}

TEST(Gmm, LogAddMatchesDirectSum) {
  EXPECT_NEAR(log_add(std::log(0.25), std::log(0.5)), std::log(0.75), 1e-12);
  EXPECT_EQ(log_add(kLogZero, -3.0), -3.0);
  EXPECT_NEAR(log_add(-1000.0, -1000.0), -1000.0 + std::log(2.0), 1e-9);  // no underflow
}

TEST(Gmm, DensityIsTheNormalPdf) {
  const Gaussian g = make({1.0, -2.0}, {4.0, 0.25});
  const float x[2] = {2.0f, -1.5f};
  const double expected = std::log(1.0 / (2.0 * std::numbers::pi * std::sqrt(4.0 * 0.25))) -
                          0.5 * (1.0 / 4.0 + 0.25 / 0.25);
  EXPECT_NEAR(g.log_density(x), expected, 1e-9);
}

TEST(Gmm, ScorerAgreesWithTheReferenceFormula) {
  Gmm gmm{{0.3, 0.7}, {make({0.0, 0.0}, {1.0, 1.0}), make({3.0, 1.0}, {0.5, 2.0})}};
  const GmmScorer scorer({gmm});
  const float x[2] = {1.0f, 0.5f};
  EXPECT_NEAR(scorer.log_likelihood(0, x), gmm.log_likelihood(x), 1e-5);
  std::vector<double> comps;
  const double total = scorer.component_log_likelihoods(0, x, comps);
  ASSERT_EQ(comps.size(), 2u);
  EXPECT_NEAR(total, log_add(comps[0], comps[1]), 1e-12);
  EXPECT_NEAR(comps[0], std::log(0.3) + gmm.components[0].log_density(x), 1e-5);
}

TEST(Gmm, SplitHalvesTheHeaviestAndMovesMeansApart) {
  Gmm gmm{{0.2, 0.8}, {make({0.0}, {1.0}), make({10.0}, {4.0})}};
  split_mixtures(gmm, 3);
  ASSERT_EQ(gmm.size(), 3);
  EXPECT_DOUBLE_EQ(gmm.weights[1], 0.4);
  EXPECT_DOUBLE_EQ(gmm.weights[2], 0.4);
  EXPECT_DOUBLE_EQ(gmm.components[1].mean[0], 10.0 + 0.2 * 2.0);
  EXPECT_DOUBLE_EQ(gmm.components[2].mean[0], 10.0 - 0.2 * 2.0);
  EXPECT_DOUBLE_EQ(gmm.components[2].variance[0], 4.0);
}

}  // namespace
}  // namespace speechface::hmm
