#include "face/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/error.h"
#include "face/test_corpus.h"

namespace speechface::face {
namespace {

FaceModel identity_model(int markers) {
  FaceModel m;
  m.base = Eigen::VectorXd::Zero(3 * markers);
  m.components = Eigen::MatrixXd::Identity(3 * markers, 3 * markers);
  return m;
}

TEST(Evaluation, ErrorIsTheMeanEuclideanDistancePerMarkerAndFrame) {
  const FaceModel model = identity_model(2);
  Eigen::MatrixXd recorded = Eigen::MatrixXd::Zero(4, 6);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(4, 6);
  weights.block(0, 0, 4, 3).rowwise() = Eigen::RowVector3d(3, 4, 0);  // marker 1 off by 5 mm
  const ErrorSum e = marker_error(model, recorded, weights);
  EXPECT_EQ(e.count, 8);
  EXPECT_DOUBLE_EQ(e.mean(), 2.5);  // (5 + 0) / 2 markers
  recorded(1, 3) = std::nan("");    // a gap in the recording is skipped, not counted
  EXPECT_EQ(marker_error(model, recorded, weights).count, 7);
}

TEST(Evaluation, LengthsMayDifferOnlyByAFewFrames) {
  const FaceModel model = identity_model(1);
  EXPECT_EQ(marker_error(model, Eigen::MatrixXd::Zero(10, 3), Eigen::MatrixXd::Zero(12, 3)).count, 10);
  EXPECT_THROW(marker_error(model, Eigen::MatrixXd::Zero(10, 3), Eigen::MatrixXd::Zero(20, 3)), Error);
  EXPECT_THROW(marker_error(model, Eigen::MatrixXd::Zero(10, 6), Eigen::MatrixXd::Zero(10, 3)), Error);
}

TEST(Evaluation, OnePhoneOneMouthGivesTheNoiseLevel) {
  test::SyntheticOptions o;
  o.noise_mm = 0.2;
  o.coarticulation = 0;
  o.train_utterances = 80;
  o.test_utterances = 20;
  const test::SyntheticCorpus corpus = test::make_synthetic_corpus(o);
  FaceTrainOptions options;
  options.pca.components = 3;  // the mouths span 3 latent dimensions
  const FaceModelFile model = train_face_model(corpus.train, options);
  // Recorded = exact mouth + noise; the model's mean mouth is (nearly) exact, so E is the
  // mean length of 3-D Gaussian noise: sigma * 2 sqrt(2 / pi).
  const double expected = o.noise_mm * 2 * std::sqrt(2 / std::numbers::pi);
  const auto e = evaluate_set(model.pca, model.tables, test::as_eval_set(corpus.test), {Method::v, Method::psv});
  EXPECT_NEAR(e.at("v"), expected, 0.05 * expected);
  EXPECT_NEAR(e.at("psv"), expected, 0.1 * expected);
  EXPECT_GT(model.pca.contribution[0] + model.pca.contribution[1] + model.pca.contribution[2], 0.99);
}

TEST(Evaluation, TableFormats) {
  TableResult t;
  t.closed = {{"v", 2.31}, {"psv", 2.0}};
  t.open = {{"v", 2.4}, {"psv", 2.15}};
  t.components = 5;
  t.contribution = {0.6, 0.2, 0.1, 0.05, 0.02};
  t.phone_accuracy = 71.5;
  const nlohmann::json j = t.to_json();
  EXPECT_DOUBLE_EQ(j["closed"]["v"].get<double>(), 2.31);
  EXPECT_DOUBLE_EQ(j["open"]["psv"].get<double>(), 2.15);
  EXPECT_EQ(j["components"].get<int>(), 5);
  EXPECT_FALSE(j.contains("closed_forced"));
  const std::string md = t.to_markdown();
  EXPECT_NE(md.find("| psv | 2.00 | 2.15 | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("cumulative 0.970"), std::string::npos) << md;
  EXPECT_NE(md.find("phone accuracy 71.5 %"), std::string::npos) << md;
}

}  // namespace
}  // namespace speechface::face
