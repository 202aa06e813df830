// The paper's ordering on a corpus whose mouths depend on their neighbours' visemes, and the
// beyond-paper MLPG method against it. Trained on the true state paths (forced alignment).
#include <gtest/gtest.h>

#include <algorithm>

#include "face/evaluation.h"
#include "face/test_corpus.h"

namespace speechface::face {
namespace {

double mean_squared_second_difference(const Eigen::MatrixXd& w) {
  double sum = 0;
  for (Eigen::Index t = 1; t + 1 < w.rows(); ++t) sum += (w.row(t + 1) - 2 * w.row(t) + w.row(t - 1)).squaredNorm();
  return sum / static_cast<double>(w.rows() - 2);
}

class Coarticulated : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::SyntheticOptions o;
    o.coarticulation = 0.5;
    o.smoothing_frames = 2.0;
    o.noise_mm = 0.05;
    corpus_ = new test::SyntheticCorpus(test::make_synthetic_corpus(o));
    model_ = new FaceModelFile(train_face_model(corpus_->train, FaceTrainOptions{}));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete corpus_;
  }
  static test::SyntheticCorpus* corpus_;
  static FaceModelFile* model_;
};
test::SyntheticCorpus* Coarticulated::corpus_ = nullptr;
FaceModelFile* Coarticulated::model_ = nullptr;

TEST_F(Coarticulated, ContextsLowerTheErrorInThePapersOrder) {
  for (const auto* set : {&corpus_->train, &corpus_->test}) {
    const auto e = evaluate_set(model_->pca, model_->tables, test::as_eval_set(*set), all_methods());
    const char* name = set == &corpus_->train ? "closed" : "open";
    std::printf("%s: V %.3f  SV %.3f  PSV %.3f  psv-mlpg %.3f  sv-mlpg %.3f  v-mlpg %.3f  psv-mge %.3f  sv-mge %.3f  v-mge %.3f mm\n",
                name, e.at("v"), e.at("sv"), e.at("psv"), e.at("psv-mlpg"), e.at("sv-mlpg"), e.at("v-mlpg"), e.at("psv-mge"),
                e.at("sv-mge"), e.at("v-mge"));
    EXPECT_GT(e.at("v"), e.at("sv")) << name;
    EXPECT_GT(e.at("sv"), e.at("psv")) << name;
    EXPECT_LE(e.at("psv-mlpg"), e.at("psv")) << name;
  }
}

TEST_F(Coarticulated, MlpgIsSmootherThanPsv) {
  double psv = 0, ours = 0;
  for (const AlignedFaceUtterance& u : corpus_->test) {
    psv += mean_squared_second_difference(synthesize(model_->tables, u.phone, u.state, Method::psv));
    ours += mean_squared_second_difference(synthesize(model_->tables, u.phone, u.state, Method::psv_mlpg));
  }
  std::printf("mean squared second difference: psv %.4g, psv-mlpg %.4g\n", psv, ours);
  EXPECT_LT(ours, 0.5 * psv);
}

TEST_F(Coarticulated, PsvUsesItsContextsOnTheOpenSet) {
  std::array<int, 4> levels{0, 0, 0, 0};
  for (const AlignedFaceUtterance& u : corpus_->test) {
    const Synthesis s = synthesize_detailed(model_->tables, u.phone, u.state, Method::psv);
    for (int l = 0; l < 4; ++l) levels[l] += s.level_counts[l];
  }
  std::printf("open-set lookups: psv %d, sv %d, v %d, fallback %d\n", levels[0], levels[1], levels[2], levels[3]);
  EXPECT_GT(levels[0], 5 * (levels[1] + levels[2]));
  EXPECT_EQ(levels[3], 0);
}

TEST_F(Coarticulated, RecognitionErrorsDegradeGracefully) {
  // A recogniser's mistakes: every 4th speech phone instance relabelled (a neighbouring phone
  // of the inventory, or one the model never saw). Markers stay the truth.
  std::vector<EvalUtterance> decoded = test::as_eval_set(corpus_->test);
  int changed = 0, unknown = 0;
  for (EvalUtterance& u : decoded) {
    const std::vector<Segment> segments = segment_frames(u.phone, u.state);
    for (std::size_t i = 1; i + 1 < segments.size(); ++i) {
      if (i % 4 != 0) continue;
      const auto at = std::find(corpus_->phones.begin(), corpus_->phones.end(), segments[i].phone);
      const std::size_t p = static_cast<std::size_t>(at - corpus_->phones.begin());
      const std::string wrong = changed % 5 == 4 ? "zh" : corpus_->phones[(p + 1) % corpus_->phones.size()];
      unknown += wrong == "zh" ? segments[i].end - segments[i].begin : 0;
      ++changed;
      for (int t = segments[i].begin; t < segments[i].end; ++t) u.phone[static_cast<std::size_t>(t)] = wrong;
    }
  }
  ASSERT_GT(changed, 20);
  const auto clean = evaluate_set(model_->pca, model_->tables, test::as_eval_set(corpus_->test), all_methods());
  const auto noisy = evaluate_set(model_->pca, model_->tables, decoded, all_methods());
  std::printf("with recognition errors: V %.3f  SV %.3f  PSV %.3f  psv-mlpg %.3f mm\n", noisy.at("v"), noisy.at("sv"),
              noisy.at("psv"), noisy.at("psv-mlpg"));
  for (const char* m : {"v", "sv", "psv", "psv-mlpg"}) {
    EXPECT_GT(noisy.at(m), clean.at(m)) << m;
    EXPECT_LT(noisy.at(m), 3 * clean.at(m)) << m << ": errors in some phones must not ruin the rest";
  }
  EXPECT_LE(noisy.at("psv-mlpg"), noisy.at("psv"));
  int fallback = 0;
  for (const EvalUtterance& u : decoded)
    fallback += synthesize_detailed(model_->tables, u.phone, u.state, Method::psv).level_counts[3];
  EXPECT_EQ(fallback, unknown) << "exactly the unknown phone's frames fall back to the closed mouth";
}

}  // namespace
}  // namespace speechface::face
