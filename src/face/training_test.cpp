#include "face/training.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "face/test_corpus.h"

namespace speechface::face {
namespace {

std::vector<AlignedFaceUtterance> corpus() {
  test::SyntheticOptions o;
  o.train_utterances = 20;
  o.test_utterances = 0;
  o.noise_mm = 0.01;
  return test::make_synthetic_corpus(o).train;
}

std::string error_of(std::vector<AlignedFaceUtterance> set, const FaceTrainOptions& options) {
  try {
    train_face_model(set, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Training, OneCallFromMarkersAndAlignmentsToAModel) {
  test::SyntheticOptions o;
  o.train_utterances = 20;
  o.test_utterances = 0;
  o.noise_mm = 0.01;
  const test::SyntheticCorpus c = test::make_synthetic_corpus(o);
  const FaceModelFile m = train_face_model(c.train, FaceTrainOptions{});
  EXPECT_LT((m.pca.base - c.closed_face).cwiseAbs().maxCoeff(), 0.01) << "closed mouth found from the leading silences";
  long frames = 0;
  for (const auto& u : c.train) frames += static_cast<long>(u.phone.size());
  EXPECT_EQ(m.training_frames, frames);
  EXPECT_EQ(m.training_utterances, 20);
  EXPECT_EQ(m.tables.components, 5);
  EXPECT_EQ(m.tables.fallback.count, frames);
}

TEST(Training, CutsAFewSurplusFramesButRefusesMismatchedUtterances) {
  std::vector<AlignedFaceUtterance> set = corpus();
  set[3].markers.conservativeResize(set[3].markers.rows() + 2, Eigen::NoChange);
  set[3].markers.bottomRows(2).setZero();
  const FaceModelFile m = train_face_model(set, FaceTrainOptions{});
  long frames = 0;
  for (const auto& u : set) frames += static_cast<long>(u.phone.size());
  EXPECT_EQ(m.training_frames, frames) << "the two extra marker frames were cut";

  set[3].markers.conservativeResize(set[3].markers.rows() + 10, Eigen::NoChange);
  EXPECT_NE(error_of(set, FaceTrainOptions{}).find("utterance 'train3'"), std::string::npos);
}

TEST(Training, ExplicitBaseAndMarkerNames) {
  const std::vector<AlignedFaceUtterance> set = corpus();
  FaceTrainOptions options;
  options.base = Eigen::VectorXd::Zero(18);
  EXPECT_TRUE(train_face_model(set, options).pca.base.isZero());
  options.marker_names = {"a", "b"};
  EXPECT_NE(error_of(set, options).find("2 marker names for 6 markers"), std::string::npos);
}

TEST(Training, SkippingTheEndOfTheLeadingSilenceChangesTheBase) {
  // Mark the last leading-silence frame of every utterance with a wide-open mouth.
  std::vector<AlignedFaceUtterance> set = corpus();
  for (auto& u : set) {
    const int lead = leading_silence_frames(u.phone, {"sil"});
    u.markers.row(lead - 1).array() += 30.0;
  }
  const FaceModelFile with = train_face_model(set, FaceTrainOptions{});
  FaceTrainOptions skip;
  skip.base_skip_tail_frames = 1;
  const FaceModelFile without = train_face_model(set, skip);
  EXPECT_GT(with.pca.base(0) - without.pca.base(0), 1.0);
}

}  // namespace
}  // namespace speechface::face
