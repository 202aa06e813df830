#include "hmm/adaptation.h"

#include <gtest/gtest.h>

#include "hmm/synthetic_test_data.h"

namespace speechface::hmm {
namespace {

// Another "speaker": every mean of the true models moved by mu -> 1.1 mu + 1.5.
HmmSet other_speaker(const HmmSet& set) {
  HmmSet out = set;
  for (std::size_t s = 0; s < out.states().size(); ++s)
    for (Gaussian& g : out.state(static_cast<int>(s)).gmm.components) g.mean = (1.1 * g.mean.array() + 1.5).matrix();
  return out;
}

// The state path a draw() went through.
std::vector<FrameState> true_path(const HmmSet& set, const testdata::Synthetic& s) {
  std::vector<FrameState> path;
  std::size_t i = 0;
  for (const std::string& p : s.utterance.phones)
    for (int state = 0; state < 3; ++state, ++i)
      for (int f = 0; f < s.state_frames[i]; ++f) path.push_back({set.find(p), state});
  return path;
}

double mean_error(const HmmSet& a, const HmmSet& b) {
  double e = 0;
  for (std::size_t s = 0; s < a.states().size(); ++s)
    e += (a.states()[s].gmm.components[0].mean - b.states()[s].gmm.components[0].mean).norm();
  return e / static_cast<double>(a.states().size());
}

TEST(Adaptation, MllrRecoversAnAffineSpeakerShift) {
  const HmmSet model = testdata::true_models();
  const HmmSet speaker = other_speaker(model);
  std::vector<testdata::Synthetic> draws;
  std::vector<std::vector<FrameState>> paths;
  std::vector<const Eigen::MatrixXf*> features;
  for (unsigned seed = 1; seed <= 20; ++seed) draws.push_back(testdata::draw(speaker, {"sil", "a", "b", "c", "d", "sil"}, seed));
  for (const auto& d : draws) {
    paths.push_back(true_path(model, d));
    features.push_back(&d.utterance.features);
  }
  AdaptationOptions options;
  options.blocks = {{0, 4}};
  options.min_class_frames = 100000;  // one shared transform: the shift is the same everywhere
  AdaptationReport report;
  const HmmSet adapted = adapt_means(model, features, paths, options, &report);
  ASSERT_TRUE(report.adapted) << report.reason;
  EXPECT_GT(report.log_likelihood_after, report.log_likelihood_before + 1.0);
  const double before = mean_error(model, speaker), after = mean_error(adapted, speaker);
  EXPECT_LT(after, 0.1 * before) << before << " -> " << after;
  // Variances and weights are untouched: MLLR here moves means only.
  EXPECT_EQ(adapted.states()[3].gmm.components[0].variance, model.states()[3].gmm.components[0].variance);
}

TEST(Adaptation, TooLittleSpeechLeavesTheModelAsItIsAndSaysWhy) {
  const HmmSet model = testdata::true_models();
  const testdata::Synthetic d = testdata::draw(other_speaker(model), {"sil", "a", "sil"}, 3);
  AdaptationOptions options;
  options.blocks = {{0, 4}};
  AdaptationReport report;
  const HmmSet adapted = adapt_means(model, {&d.utterance.features}, {true_path(model, d)}, options, &report);
  EXPECT_FALSE(report.adapted);
  EXPECT_NE(report.reason.find("fewer than the 100"), std::string::npos) << report.reason;
  EXPECT_EQ(mean_error(adapted, model), 0.0);
}

TEST(Adaptation, ARidgeAsLargeAsTheDataKeepsTheModelNearIdentity) {
  const HmmSet model = testdata::true_models();
  const HmmSet speaker = other_speaker(model);
  std::vector<testdata::Synthetic> draws;
  for (unsigned seed = 1; seed <= 10; ++seed) draws.push_back(testdata::draw(speaker, {"sil", "a", "b", "c", "d", "sil"}, seed));
  std::vector<std::vector<FrameState>> paths;
  std::vector<const Eigen::MatrixXf*> features;
  for (const auto& d : draws) {
    paths.push_back(true_path(model, d));
    features.push_back(&d.utterance.features);
  }
  AdaptationOptions weak, strong;
  weak.blocks = strong.blocks = {{0, 4}};
  strong.ridge_frames = 1e7;
  const double moved_weak = mean_error(adapt_means(model, features, paths, weak), model);
  const double moved_strong = mean_error(adapt_means(model, features, paths, strong), model);
  EXPECT_LT(moved_strong, 0.01 * moved_weak);
}

}  // namespace
}  // namespace speechface::hmm
