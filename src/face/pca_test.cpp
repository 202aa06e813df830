#include "face/pca.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"

namespace speechface::face {
namespace {

Eigen::MatrixXd random_frames(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = 10.0 * normal(rng) + 3.0 * c;
  return m;
}

TEST(Pca, AllComponentsReconstructTrainingFrames) {
  const Eigen::MatrixXd frames = random_frames(300, 12, 1);
  const Eigen::VectorXd base = frames.row(0).transpose();
  PcaOptions options;
  options.components = 12;  // all of them; the eigen-decomposition still uses every 10th frame
  const PcaFaceBasis model = fit_pca(frames, base, options);
  EXPECT_EQ(model.training_frames, 30);
  const Eigen::MatrixXd back = model.reconstruct_frames(model.project_frames(frames));
  EXPECT_LT((back - frames).cwiseAbs().maxCoeff(), 1e-6);
  for (int r : {0, 7, 299})
    EXPECT_LT((model.reconstruct(model.project(frames.row(r).transpose())) - frames.row(r).transpose()).norm(), 1e-6);
}

TEST(Pca, ComponentsAreOrthonormalAndEigenvaluesDescend) {
  const Eigen::MatrixXd frames = random_frames(400, 15, 2);
  const PcaFaceBasis model = fit_pca(frames, frames.colwise().mean().transpose(), PcaOptions{});
  ASSERT_EQ(model.num_components(), 5);
  const Eigen::MatrixXd gram = model.components.transpose() * model.components;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(5, 5)).cwiseAbs().maxCoeff(), 1e-10);
  ASSERT_EQ(model.eigenvalues.size(), 15);
  for (int i = 1; i < 15; ++i) EXPECT_GE(model.eigenvalues(i - 1), model.eigenvalues(i));
  double all = model.eigenvalues.sum();
  for (int q = 0; q < 5; ++q) EXPECT_NEAR(model.contribution[q], model.eigenvalues(q) / all, 1e-12);
}

TEST(Pca, ComponentsFollowTheDataDirectionsWithDeterministicSign) {
  // Variation only along two known orthogonal directions: PCA must find them.
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd d1 = Eigen::VectorXd::Zero(9), d2 = Eigen::VectorXd::Zero(9);
  d1(0) = d1(4) = std::sqrt(0.5);
  d2(2) = -1;
  Eigen::MatrixXd frames(500, 9);
  const Eigen::VectorXd base = Eigen::VectorXd::LinSpaced(9, -4, 4);
  // Both directions mostly on their positive side (an opening mouth only goes one way).
  for (int r = 0; r < 500; ++r)
    frames.row(r) = (base + (5 + 5 * normal(rng)) * d1 + (1 + normal(rng)) * d2).transpose();
  PcaOptions options;
  options.components = 2;
  const PcaFaceBasis model = fit_pca(frames, base, options);
  // Both components lie in span{d1, d2}; the larger variance (d1) comes first.
  for (int q = 0; q < 2; ++q) {
    const double a = model.components.col(q).dot(d1), b = model.components.col(q).dot(d2);
    EXPECT_NEAR(a * a + b * b, 1.0, 1e-9);
  }
  EXPECT_GT(std::abs(model.components.col(0).dot(d1)), 0.99);
  EXPECT_GT(std::abs(model.components.col(1).dot(d2)), 0.99);
  EXPECT_GT(model.components.col(0).dot(d1), 0) << "signed so that the mean weight is positive";
  EXPECT_GT(model.components.col(1).dot(d2), 0);
  EXPECT_GT(model.project_frames(frames).colwise().mean().minCoeff(), 0);
  EXPECT_NEAR(model.contribution[0] + model.contribution[1], 1.0, 1e-9);
}

TEST(Pca, MinContributionPicksTheSmallestEnoughK) {
  const Eigen::MatrixXd frames = random_frames(600, 12, 4);
  PcaOptions options;
  options.min_contribution = 0.8;
  const PcaFaceBasis model = fit_pca(frames, frames.row(1).transpose(), options);
  const int k = model.num_components();
  const double total = model.eigenvalues.sum();
  const double with_k = model.eigenvalues.head(k).sum() / total;
  const double with_k_minus_1 = model.eigenvalues.head(k - 1).sum() / total;
  EXPECT_GE(with_k, 0.8);
  EXPECT_LT(with_k_minus_1, 0.8);
}

TEST(Pca, WeightRangeCoversEveryFrameNotOnlyTheSubsample) {
  Eigen::MatrixXd frames = random_frames(100, 6, 5);
  frames.row(5) *= 50.0;  // an extreme frame the every-10th subsample skips
  const PcaFaceBasis model = fit_pca(frames, frames.row(0).transpose(), PcaOptions{});
  const Eigen::VectorXd w = model.project(frames.row(5).transpose());
  for (int q = 0; q < model.num_components(); ++q) {
    EXPECT_LE(model.weight_min(q), w(q) + 1e-9);
    EXPECT_GE(model.weight_max(q), w(q) - 1e-9);
  }
  // The extreme frame sets the range of PCA1 (at one end or the other).
  EXPECT_NEAR(std::min(std::abs(model.weight_min(0) - w(0)), std::abs(model.weight_max(0) - w(0))), 0.0, 1e-9);

  // PCA'_q+- : the extreme faces lie at the range ends along their component.
  for (int q = 0; q < model.num_components(); ++q) {
    EXPECT_NEAR(model.project(model.extreme_face(q, true))(q), model.weight_max(q), 1e-9);
    EXPECT_NEAR(model.project(model.extreme_face(q, false))(q), model.weight_min(q), 1e-9);
    EXPECT_NEAR(model.project(model.extreme_face(q, true)).norm(), std::abs(model.weight_max(q)), 1e-9);
  }
  EXPECT_THROW(model.extreme_face(model.num_components(), true), Error);
}

TEST(Pca, BaseIsTheClosedMouthMeanNotTheAverage) {
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0.0, 0.1);
  const Eigen::VectorXd closed = Eigen::VectorXd::LinSpaced(6, 1, 6);
  Eigen::VectorXd open = closed;
  open(1) += 8;  // lower lip down
  open(4) -= 3;
  std::vector<Eigen::MatrixXd> utterances;
  std::vector<int> leading;
  std::vector<std::string> silence{"sil", "sp"};
  for (int u = 0; u < 4; ++u) {
    std::vector<std::string> phones;
    Eigen::MatrixXd m(40, 6);
    for (int t = 0; t < 40; ++t) {
      const bool quiet = t < 5 + u;
      phones.push_back(quiet ? (t % 2 ? "sp" : "sil") : "a");
      const Eigen::VectorXd f = quiet ? closed : open;
      for (int i = 0; i < 6; ++i) m(t, i) = f(i) + noise(rng);
    }
    utterances.push_back(m);
    leading.push_back(leading_silence_frames(phones, silence));
    EXPECT_EQ(leading.back(), 5 + u);
  }
  const Eigen::VectorXd base = closed_mouth_base(utterances, leading);
  EXPECT_LT((base - closed).cwiseAbs().maxCoeff(), 0.15);
  Eigen::VectorXd average = Eigen::VectorXd::Zero(6);
  for (const auto& m : utterances) average += m.colwise().mean().transpose() / 4.0;
  EXPECT_GT((base - average).norm(), 5.0) << "the base must not be the average face";

  // With this base, closed-mouth frames get (nearly) zero weights.
  Eigen::MatrixXd all(160, 6);
  for (int u = 0; u < 4; ++u) all.middleRows(40 * u, 40) = utterances[u];
  PcaOptions options;
  options.components = 1;
  const PcaFaceBasis model = fit_pca(all, base, options);
  EXPECT_LT(std::abs(model.project(utterances[0].row(0).transpose())(0)), 0.5);
  EXPECT_GT(std::abs(model.project(utterances[0].row(20).transpose())(0)), 7.0);
}

TEST(Pca, ClearErrors) {
  Eigen::MatrixXd frames = random_frames(20, 6, 7);
  frames(3, 4) = std::nan("");
  try {
    fit_pca(frames, Eigen::VectorXd::Zero(6), PcaOptions{});
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3, value 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_pca(random_frames(20, 7, 8), Eigen::VectorXd::Zero(7), PcaOptions{}), Error);  // not 3 per marker
  EXPECT_THROW(fit_pca(random_frames(20, 6, 8), Eigen::VectorXd::Zero(3), PcaOptions{}), Error);  // base size
  PcaOptions too_many;
  too_many.components = 7;
  EXPECT_THROW(fit_pca(random_frames(20, 6, 8), Eigen::VectorXd::Zero(6), too_many), Error);
  try {
    closed_mouth_base({random_frames(5, 6, 9)}, {0});
    FAIL() << "no leading silence accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("silence"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace speechface::face
