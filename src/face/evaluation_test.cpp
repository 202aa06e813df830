#include "face/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/error.h"
#include "face/test_corpus.h"

namespace speechface::face {
namespace {

PcaFaceBasis identity_model(int markers) {
  PcaFaceBasis m;
  m.base = Eigen::VectorXd::Zero(3 * markers);
  m.components = Eigen::MatrixXd::Identity(3 * markers, 3 * markers);
  return m;
}

TEST(Evaluation, ErrorIsTheMeanEuclideanDistancePerMarkerAndFrame) {
  const PcaFaceBasis model = identity_model(2);
  Eigen::MatrixXd recorded = Eigen::MatrixXd::Zero(4, 6);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(4, 6);
  weights.block(0, 0, 4, 3).rowwise() = Eigen::RowVector3d(3, 4, 0);  // marker 1 off by 5 mm
  const ErrorSum e = marker_error(model, recorded, weights);
  EXPECT_EQ(e.count, 8);
  EXPECT_DOUBLE_EQ(e.mean(), 2.5);  // (5 + 0) / 2 markers
  recorded(1, 3) = std::nan("");    // a gap in the recording is skipped, not counted
  EXPECT_EQ(marker_error(model, recorded, weights).count, 7);
}

// Two markers, lip_upper at the origin and lip_lower 1 mm below it at rest; the one weight
// opens the lower lip by 1 mm per unit. "AA" opens 8 mm, "IY" 4 mm, "B" shuts.
TEST(Evaluation, LipClosureIsTheGapErrorWhereTheRecordingIsShut) {
  PcaFaceBasis model;
  model.base = (Eigen::VectorXd(6) << 0, 0, 0, 0, -1, 0).finished();
  model.components = (Eigen::MatrixXd(6, 1) << 0, 0, 0, 0, -1, 0).finished();
  model.marker_names = {"lip_upper", "lip_lower"};
  const std::vector<std::string> phones{"sil", "sil", "AA", "AA", "AA", "B", "B", "IY", "IY", "sil"};
  const std::vector<int> states(phones.size(), 0);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(phones.size()), 1);
  for (std::size_t t = 0; t < phones.size(); ++t) weights(static_cast<Eigen::Index>(t), 0) = phones[t] == "AA" ? 8.0 : phones[t] == "IY" ? 4.0 : 0.0;
  const MappingTables tables = train_mapping({{phones, states, weights}}, MappingOptions{});
  const EvalUtterance u{"u", model.reconstruct_frames(weights), phones, states};

  // HMM-V gives every frame its phone's mean: the shut B frames come out shut.
  EXPECT_NEAR(evaluate_lip_closure(model, tables, {u}, {Method::v}).at("v"), 0.0, 1e-9);
  // A mouth that never shuts: B left 2 mm open is 2 mm wrong at both B frames; the silences
  // (shut too) are not counted, nor are the open frames.
  MappingTables open_b = tables;
  for (auto* level : {&open_b.v, &open_b.sv, &open_b.psv})
    for (auto& [key, stats] : *level)
      if (key.phone == "B") stats.mean[0] = 2.0;
  EXPECT_NEAR(evaluate_lip_closure(model, open_b, {u}, {Method::v}).at("v"), 2.0, 1e-9);
  // Without lip markers there is nothing to measure.
  model.marker_names = {"a", "b"};
  EXPECT_TRUE(evaluate_lip_closure(model, tables, {u}, {Method::v}).empty());
}

TEST(Evaluation, LengthsMayDifferOnlyByAFewFrames) {
  const PcaFaceBasis model = identity_model(1);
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
