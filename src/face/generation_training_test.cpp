#include "face/generation_training.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "face/evaluation.h"
#include "face/synthesis.h"
#include "face/test_corpus.h"
#include "face/training.h"

namespace speechface::face {
namespace {

class GenerationTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::SyntheticOptions o;
    o.train_utterances = 60;
    o.coarticulation = 0.5;
    o.smoothing_frames = 2.0;
    corpus_ = new test::SyntheticCorpus(test::make_synthetic_corpus(o));
    FaceTrainOptions options;
    options.generation.reset();  // ML tables only; each test trains the generation means itself
    model_ = new FaceModelFile(train_face_model(corpus_->train, options));
    aligned_ = new std::vector<AlignedUtterance>;
    for (const AlignedFaceUtterance& u : corpus_->train)
      aligned_->push_back({u.phone, u.state, model_->pca.project_frames(u.markers)});
  }
  static void TearDownTestSuite() {
    delete aligned_;
    delete model_;
    delete corpus_;
  }
  // What MGE minimises for the V table: squared generation error of every training
  // utterance plus the ridge towards the ML means.
  static double objective(const MappingTables& t, double ridge) {
    double sum = 0;
    for (const AlignedUtterance& a : *aligned_) sum += (synthesize(t, a.phone, a.state, Method::v_mge) - a.weights).squaredNorm();
    for (const auto& [key, s] : t.v)
      if (s.generation_mean.size()) sum += ridge * (s.generation_mean - s.mean).squaredNorm();
    return sum;
  }
  static test::SyntheticCorpus* corpus_;
  static FaceModelFile* model_;
  static std::vector<AlignedUtterance>* aligned_;
};
test::SyntheticCorpus* GenerationTraining::corpus_ = nullptr;
FaceModelFile* GenerationTraining::model_ = nullptr;
std::vector<AlignedUtterance>* GenerationTraining::aligned_ = nullptr;

TEST_F(GenerationTraining, FindsTheMinimumOfItsObjective) {
  constexpr double ridge = 5.0;
  MappingTables t = model_->tables;
  for (auto& [key, s] : t.v) s.generation_mean = s.mean;  // the ML start
  const double at_ml = objective(t, ridge);
  train_generation_means(t, BackoffLevel::v, *aligned_, {ridge});
  const double at_mge = objective(t, ridge);
  EXPECT_LT(at_mge, 0.9 * at_ml);
  // Moving any one mean either way only makes it worse.
  std::mt19937 rng(3);
  std::vector<ParameterStats*> entries;
  for (auto& [key, s] : t.v) entries.push_back(&s);
  for (int trial = 0; trial < 12; ++trial) {
    ParameterStats& s = *entries[std::uniform_int_distribution<std::size_t>(0, entries.size() - 1)(rng)];
    const Eigen::Index i = std::uniform_int_distribution<Eigen::Index>(0, s.mean.size() - 1)(rng);
    for (double step : {-1e-2, 1e-2}) {
      s.generation_mean[i] += step;
      EXPECT_GT(objective(t, ridge), at_mge) << "entry mean " << i << " step " << step;
      s.generation_mean[i] -= step;
    }
  }
}

TEST_F(GenerationTraining, AStrongRidgeKeepsEveryLevelAtItsParent) {
  MappingTables t = model_->tables;
  for (BackoffLevel level : {BackoffLevel::v, BackoffLevel::sv, BackoffLevel::psv})
    train_generation_means(t, level, *aligned_, {1e12});
  for (const auto& [key, s] : t.v) EXPECT_LT((s.generation_mean - s.mean).cwiseAbs().maxCoeff(), 1e-6) << key.phone;
  for (const auto& [key, s] : t.psv) {
    const ParameterStats& parent = t.sv.at(parent_key(key));
    EXPECT_LT((s.generation_mean - parent.generation_mean).cwiseAbs().maxCoeff(), 1e-6) << key.phone;
  }
}

TEST_F(GenerationTraining, LowersTheErrorOfMlpgOnBothSets) {
  MappingTables t = model_->tables;
  for (BackoffLevel level : {BackoffLevel::v, BackoffLevel::sv, BackoffLevel::psv})
    train_generation_means(t, level, *aligned_, GenerationTrainingOptions{});
  for (const auto* set : {&corpus_->train, &corpus_->test}) {
    const auto e = evaluate_set(model_->pca, t, test::as_eval_set(*set), all_methods());
    const char* name = set == &corpus_->train ? "closed" : "open";
    std::printf("%s: v-mlpg %.3f v-mge %.3f  psv-mlpg %.3f psv-mge %.3f mm\n", name, e.at("v-mlpg"), e.at("v-mge"),
                e.at("psv-mlpg"), e.at("psv-mge"));
    EXPECT_LT(e.at("v-mge"), e.at("v-mlpg")) << name;
    EXPECT_LT(e.at("psv-mge"), e.at("psv-mlpg")) << name;
  }
}

TEST_F(GenerationTraining, LeavesAForcedClosedMouthAlone) {
  FaceTrainOptions options;
  options.mapping.silence = SilencePolicy::closed_mouth;
  const FaceModelFile closed = train_face_model(corpus_->train, options);
  int silences = 0;
  for (const auto& [key, s] : closed.tables.v) {
    if (!closed.tables.is_silence(key.phone)) {
      EXPECT_EQ(s.generation_mean.size(), s.mean.size()) << key.phone;
      continue;
    }
    ++silences;
    EXPECT_EQ(s.generation_mean.size(), 0) << key.phone;
  }
  EXPECT_GT(silences, 0);
  const AlignedUtterance& a = aligned_->front();
  const Eigen::MatrixXd w = synthesize(closed.tables, a.phone, a.state, Method::psv_mge);
  EXPECT_TRUE(w.allFinite());
}

TEST_F(GenerationTraining, RefusesANonPositiveRidge) {
  MappingTables t = model_->tables;
  EXPECT_THROW(train_generation_means(t, BackoffLevel::v, *aligned_, {0.0}), Error);
  EXPECT_THROW(train_generation_means(t, BackoffLevel::fallback, *aligned_, {1.0}), Error);
}

}  // namespace
}  // namespace speechface::face
