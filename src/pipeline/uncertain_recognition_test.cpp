#include "pipeline/uncertain_recognition.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "audio/features.h"
#include "pipeline/animate.h"
#include "pipeline/model_folder.h"
#include "pipeline/script.h"

namespace speechface::pipeline {
namespace {

SpeechFaceModel shipped() { return load_model(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets" / "model"); }

// Posteriors over the shipped model's loop states for `frames` frames, all zero.
hmm::LoopPosteriors empty_posteriors(const hmm::HmmSet& set, Eigen::Index frames) {
  hmm::LoopPosteriors p;
  for (int m = 0; m < set.model_count(); ++m)
    for (int s = 0; s < set.model(m).emitting_count(); ++s) p.state.push_back({m, s});
  p.gamma = Eigen::MatrixXd::Zero(frames, static_cast<Eigen::Index>(p.state.size()));
  return p;
}

Eigen::Index column(const hmm::LoopPosteriors& p, const hmm::HmmSet& set, const std::string& phone, int state) {
  for (std::size_t g = 0; g < p.state.size(); ++g)
    if (set.model_name(p.state[g].model) == phone && p.state[g].state == state) return static_cast<Eigen::Index>(g);
  ADD_FAILURE() << "no loop state " << phone << " " << state;
  return 0;
}

TEST(ExpectedFaceWeights, ASureFrameKeepsTheBestPathsFaceAndAnUnsureOneMovesByTheShares) {
  const SpeechFaceModel model = shipped();
  const hmm::HmmSet& set = model.phones.hmms;
  const int k = model.face.pca.num_components();
  StatePath best{{"AA", "M"}, {1, 1}};
  Eigen::MatrixXd weights = Eigen::MatrixXd::Random(2, k);  // as a context table would give them
  hmm::LoopPosteriors p = empty_posteriors(set, 2);
  p.gamma(0, column(p, set, "AA", 1)) = 0.5;  // sure of the phone, unsure where its states part
  p.gamma(0, column(p, set, "AA", 2)) = 0.5;
  p.gamma(1, column(p, set, "M", 1)) = 0.25;  // three to one for AA
  p.gamma(1, column(p, set, "AA", 1)) = 0.75;
  const Eigen::MatrixXd out = expected_face_weights(model.face.tables, set, p, best, weights);
  EXPECT_TRUE(out.row(0).isApprox(weights.row(0), 1e-12));
  const Eigen::VectorXd aa = model.face.tables.lookup("AA", 1, -1, -1, face::BackoffLevel::v).stats->mean.head(k);
  const Eigen::RowVectorXd expected = 0.25 * weights.row(1) + 0.75 * aa.transpose();
  EXPECT_TRUE(out.row(1).isApprox(expected, 1e-12));
  best.phone.pop_back();
  EXPECT_THROW(expected_face_weights(model.face.tables, set, p, best, weights), Error);
}

// Mean per-marker distance (mm) between two animations of the same audio.
double marker_distance(const SpeechFaceModel& model, const AnimationResult& a, const AnimationResult& b) {
  const auto frames = static_cast<Eigen::Index>(std::min(a.animation.frames.size(), b.animation.frames.size()));
  const int k = model.face.pca.num_components();
  Eigen::MatrixXd wa(frames, k), wb(frames, k);
  for (Eigen::Index j = 0; j < frames; ++j)
    for (int q = 0; q < k; ++q) {
      wa(j, q) = a.animation.frames[static_cast<std::size_t>(j)].weights[static_cast<std::size_t>(q)];
      wb(j, q) = b.animation.frames[static_cast<std::size_t>(j)].weights[static_cast<std::size_t>(q)];
    }
  const Eigen::MatrixXd d = model.face.pca.reconstruct_frames(wa) - model.face.pca.reconstruct_frames(wb);
  double total = 0;
  for (Eigen::Index j = 0; j < frames; ++j)
    for (Eigen::Index m = 0; m + 2 < d.cols(); m += 3) total += d.row(j).segment(m, 3).norm();
  return total / static_cast<double>(frames * (d.cols() / 3));
}

// A voice the shipped model never heard (pocketsphinx-testdata's cards clips, with their
// transcription): with the model's own HMMs, the face from the audio alone comes closer to
// the face from the script when it follows recognition's uncertainty than when it follows
// the best path; the many voices' HMMs (which hear these clips) come closer than either.
TEST(ExpectedFaceWeights, OnAnotherVoiceTheAudioAloneComesCloserToTheScriptsFace) {
  const std::filesystem::path cards = "/usr/share/pocketsphinx/test/data/cards";
  if (!std::filesystem::exists(cards / "cards.transcription")) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  const SpeechFaceModel model = shipped();
  ASSERT_TRUE(model.many_voices);
  SpeechFaceModel own_only = model;
  own_only.many_voices.reset();
  std::ifstream in(cards / "cards.transcription");
  const std::regex line(R"(<s> (.*) </s> \((\d+)\))");
  double sure_total = 0, expected_total = 0, many_total = 0;
  int clips = 0;
  for (std::string text; std::getline(in, text);) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    const std::filesystem::path wav = cards / (m[2].str() + ".wav");
    AnimateOptions script, sure, expected;
    script.script_phones = phones_of_text(m[1].str(), "en", kDefaultWordPauses);
    script.script_check.refuse = false;
    sure.posterior_scale = 0;
    ASSERT_GT(expected.posterior_scale, 0);
    const AnimationResult reference = animate_file(wav, model, script);
    const AnimationResult a = animate_file(wav, own_only, sure), b = animate_file(wav, own_only, expected);
    const AnimationResult c = animate_file(wav, model, expected);
    EXPECT_EQ(a.synthesis.track.size(), b.synthesis.track.size());
    EXPECT_EQ(c.hmms, hmm::kManyVoicesFolder);
    sure_total += marker_distance(model, a, reference);
    expected_total += marker_distance(model, b, reference);
    many_total += marker_distance(model, c, reference);
    ++clips;
  }
  ASSERT_EQ(clips, 5);
  EXPECT_LT(expected_total, 0.97 * sure_total) << expected_total / clips << " against " << sure_total / clips << " mm";
  EXPECT_LT(many_total, 0.9 * expected_total) << many_total / clips << " against " << expected_total / clips << " mm";
}

TEST(ExpectedFaceWeights, AScriptedAnimationIsTheSameAtEveryScale) {
  const std::filesystem::path wav = "/usr/share/pocketsphinx/test/data/cards/003.wav";
  if (!std::filesystem::exists(wav)) GTEST_SKIP() << "pocketsphinx-testdata is not installed";
  const SpeechFaceModel model = shipped();
  AnimateOptions a, b;
  a.script_phones = b.script_phones = phones_of_text("seven of clubs", "en", kDefaultWordPauses);
  a.posterior_scale = 0;
  EXPECT_EQ(animate_file(wav, model, a).synthesis.weights, animate_file(wav, model, b).synthesis.weights);
}

}  // namespace
}  // namespace speechface::pipeline
