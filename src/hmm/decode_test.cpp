#include "hmm/decode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "audio/features.h"
#include "core/error.h"
#include "hmm/gmm.h"
#include "hmm/phone_model.h"
#include "hmm/synthetic_test_data.h"
#include "testing.h"

namespace speechface::hmm {
namespace {

TEST(ForceAlign, RecoversKnownBoundariesWithinTwoFrames) {
  const HmmSet set = testdata::true_models();
  const std::vector<std::string> phones{"sil", "a", "c", "b", "a", "d", "sil"};
  const testdata::Synthetic s = testdata::draw(set, phones, 42);
  const std::vector<PhoneSegment> seg = force_align_path(set, s.utterance.features, phones).phones;
  ASSERT_EQ(seg.size(), phones.size());
  for (std::size_t i = 0; i < seg.size(); ++i) {
    EXPECT_EQ(set.model_name(seg[i].model), phones[i]);
    EXPECT_LE(std::abs(seg[i].begin - s.utterance.segments[i].first), 2) << "phone " << i;
    EXPECT_LE(std::abs(seg[i].end - s.utterance.segments[i].second), 2) << "phone " << i;
  }
  // State level: every frame gets a state, and state boundaries are within 2 frames too.
  const std::vector<FrameState> frames = force_align(set, s.utterance.features, phones);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(s.utterance.features.rows()));
  int t = 0;
  for (std::size_t k = 0; k < s.state_frames.size(); ++k) {
    const int state = static_cast<int>(k % 3);
    int first = -1;
    for (int f = std::max(0, t - 2); f <= t + 2 && f < static_cast<int>(frames.size()); ++f)
      if (frames[f].state == state && set.model_name(frames[f].model) == phones[k / 3]) {
        first = f;
        break;
      }
    EXPECT_GE(first, 0) << "state " << k << " does not start near frame " << t;
    t += s.state_frames[k];
  }
}

TEST(ForceAlign, AddsOptionalSilenceAtTheEnds) {
  const HmmSet set = testdata::true_models();
  const testdata::Synthetic s = testdata::draw(set, {"sil", "b", "c", "sil"}, 9);
  // The transcript leaves the silences out; the aligner finds them anyway.
  const auto seg = force_align_path(set, s.utterance.features, {"b", "c"}).phones;
  ASSERT_EQ(seg.size(), 4u);
  EXPECT_EQ(set.model_name(seg.front().model), "sil");
  EXPECT_LE(std::abs(seg[1].begin - s.utterance.segments[1].first), 2);
}

TEST(ForceAlign, BadLabelsGiveClearErrors) {
  const HmmSet set = testdata::true_models();
  const testdata::Synthetic s = testdata::draw(set, {"sil", "a", "sil"}, 1);
  try {
    force_align(set, s.utterance.features, {"a", "x"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "forced alignment: phone \"x\" (number 2 in the sequence) has no model in the HMM set");
  }
  try {
    force_align(set, s.utterance.features, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "forced alignment: the phone sequence is empty");
  }
  EXPECT_EQ(force_align(set, s.utterance.features, {"a"}), force_align(set, s.utterance.features, {"a1"}))
      << "stress digits are folded for lookup";
  const std::vector<std::string> long_sequence(20, "a");
  try {
    force_align(set, s.utterance.features, long_sequence);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs at least 60 frames"), std::string::npos) << e.what();
  }
}

TEST(Recognize, FindsTheSpokenPhones) {
  const HmmSet set = testdata::true_models();
  const std::vector<std::string> phones{"sil", "d", "a", "b", "c", "a", "sil"};
  const testdata::Synthetic s = testdata::draw(set, phones, 5);
  const auto seg = recognize_path(set, PhoneBigram::uniform(set.model_count()), s.utterance.features, {}).phones;
  std::vector<std::string> got;
  for (const auto& p : seg) got.push_back(set.model_name(p.model));
  EXPECT_EQ(got, phones);
  EXPECT_EQ(seg.back().end, s.utterance.features.rows());
}

TEST(Recognize, IsDeterministicAndKeepsNoStateBetweenCalls) {
  const HmmSet set = testdata::true_models();
  const auto data = testdata::corpus(set, 6, 17);
  std::vector<std::vector<int>> seqs;
  for (const auto& u : data) {
    seqs.emplace_back();
    for (const auto& p : u.phones) seqs.back().push_back(set.find(p));
  }
  const PhoneBigram bigram = PhoneBigram::train(seqs, set.model_count());
  DecodeOptions opt;
  opt.beam = 60.0;
  const auto first = recognize(set, bigram, data[0].features, opt);
  const auto again = recognize(set, bigram, data[0].features, opt);
  const auto other = recognize(set, bigram, data[1].features, opt);
  const auto after_other = recognize(set, bigram, data[0].features, opt);
  EXPECT_EQ(first, again);
  EXPECT_EQ(first, after_other);
  EXPECT_NE(other.size(), 0u);
  EXPECT_THROW(recognize(set, bigram, Eigen::MatrixXf(0, set.dimension()), opt), Error);
}

// Partial traceback decides frames as soon as every live hypothesis agrees on them; on
// real speech with the shipped recogniser that must give exactly the full-Viterbi path.
TEST(Recognize, PartialTracebackEqualsFullViterbiOnRealSpeech) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const PhoneModel model = load_phone_model(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets" / "model");
  const Eigen::MatrixXf features = audio::read_features(data / "ljspeech" / "wav" / "LJ001-0001.wav").features;
  DecodeOptions full = model.decode, eager = model.decode;
  full.traceback_interval = full.max_undecided_frames = 1 << 30;  // decide only at the end
  eager.traceback_interval = 1;
  const DecodedPath a = recognize_path(model.hmms, model.bigram, features, full);
  const DecodedPath b = recognize_path(model.hmms, model.bigram, features, eager);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.phones, b.phones);
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  EXPECT_GT(a.phones.size(), 40u);  // a real sentence, not a silence
}

// When hypotheses stay apart longer than max_undecided_frames, the best one decides: the
// path stays one valid, contiguous path, and close to the unbounded one.
TEST(Recognize, BoundedUndecidedFramesStillGiveOneContiguousPath) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const PhoneModel model = load_phone_model(std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets" / "model");
  const Eigen::MatrixXf features = audio::read_features(data / "ljspeech" / "wav" / "LJ001-0009.wav").features;
  DecodeOptions bounded = model.decode;
  bounded.max_undecided_frames = 6;  // absurdly short, to force decisions everywhere
  const DecodedPath a = recognize_path(model.hmms, model.bigram, features, model.decode);
  const DecodedPath b = recognize_path(model.hmms, model.bigram, features, bounded);
  ASSERT_EQ(b.frames.size(), static_cast<size_t>(features.rows()));
  ASSERT_FALSE(b.phones.empty());
  EXPECT_EQ(b.phones.front().begin, 0);
  EXPECT_EQ(b.phones.back().end, features.rows());
  for (size_t i = 0; i < b.phones.size(); ++i) {
    if (i > 0) {
      EXPECT_EQ(b.phones[i].begin, b.phones[i - 1].end);
    }
    for (int t = b.phones[i].begin; t < b.phones[i].end; ++t) {
      EXPECT_EQ(b.frames[static_cast<size_t>(t)].model, b.phones[i].model);
      if (t > b.phones[i].begin) {  // left to right inside a phone
        EXPECT_GE(b.frames[static_cast<size_t>(t)].state, b.frames[static_cast<size_t>(t) - 1].state);
      }
    }
  }
  EXPECT_LE(b.log_likelihood, a.log_likelihood);  // a constrained search cannot beat Viterbi
  int same = 0;
  for (size_t t = 0; t < a.frames.size(); ++t) same += a.frames[t] == b.frames[t];
  EXPECT_GT(same, static_cast<int>(0.5 * static_cast<double>(a.frames.size())));
}

// Every state sequence of a few frames, summed by brute force: the posteriors must be the
// share of the total that runs through each state at each frame.
TEST(LoopPosteriors, EqualEveryPathSummedByBruteForce) {
  const HmmSet set = testdata::true_models(2);
  const PhoneBigram bigram = PhoneBigram::train({{0, 1, 2, 0}, {0, 3, 1, 4, 0}, {0, 2, 2, 0}}, set.model_count());
  DecodeOptions opt;
  opt.lm_scale = 3.0;
  opt.insertion_penalty = -2.0;
  const double scale = 0.3;
  const int frames = 4;
  Eigen::MatrixXf x(frames, 2);
  x << 1.0f, -2.0f, 0.5f, 3.0f, -4.0f, 1.0f, 2.0f, 2.0f;
  const LoopPosteriors got = loop_posteriors(set, bigram, x, opt, scale);
  ASSERT_EQ(got.gamma.rows(), frames);
  const auto states = static_cast<int>(got.state.size());
  ASSERT_EQ(states, 15);

  const GmmScorer scorer(set.pool_gmms());
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = x;  // the scorer reads a row
  auto log_a = [&](int m, int i, int j) { return std::log(set.transitions()[set.model(m).transition].probs(i, j)); };
  auto lm = [&](int p, int q) { return opt.lm_scale * bigram.log_prob(p, q); };
  auto arc = [&](const FrameState& from, const FrameState& to) {  // log weight of moving between frames
    const int n = set.model(from.model).emitting_count();
    double v = log_a(from.model, from.state + 1, n + 1) + lm(from.model, to.model) + opt.insertion_penalty +
               log_a(to.model, 0, to.state + 1);
    if (from.model == to.model) v = log_add(v, log_a(from.model, from.state + 1, to.state + 1));
    return v;
  };
  Eigen::MatrixXd through = Eigen::MatrixXd::Constant(frames, states, kLogZero);
  double total = kLogZero;
  std::vector<int> seq(frames, 0);
  for (int code = 0; code < 15 * 15 * 15 * 15; ++code) {
    for (int t = 0, c = code; t < frames; ++t, c /= 15) seq[t] = c % 15;
    const FrameState& first = got.state[seq[0]];
    const FrameState& last = got.state[seq[frames - 1]];
    double v = lm(PhoneBigram::kBoundary, first.model) + opt.insertion_penalty + log_a(first.model, 0, first.state + 1) +
               log_a(last.model, last.state + 1, set.model(last.model).emitting_count() + 1) +
               lm(last.model, PhoneBigram::kBoundary);
    for (int t = 0; t < frames; ++t) {
      const FrameState& s = got.state[seq[t]];
      v += scorer.log_likelihood(set.model(s.model).states[s.state], rows.row(t).data());
      if (t > 0) v += arc(got.state[seq[t - 1]], s);
    }
    v *= scale;
    if (v == kLogZero) continue;
    total = log_add(total, v);
    for (int t = 0; t < frames; ++t) through(t, seq[t]) = log_add(through(t, seq[t]), v);
  }
  for (int t = 0; t < frames; ++t)
    for (int g = 0; g < states; ++g) EXPECT_NEAR(got.gamma(t, g), std::exp(through(t, g) - total), 1e-9) << t << " " << g;
}

TEST(LoopPosteriors, AtFullScaleTheyFollowTheViterbiPath) {
  const HmmSet set = testdata::true_models();
  const testdata::Synthetic s = testdata::draw(set, {"sil", "d", "a", "b", "c", "a", "sil"}, 5);
  const PhoneBigram bigram = PhoneBigram::uniform(set.model_count());
  const std::vector<FrameState> best = recognize(set, bigram, s.utterance.features, {});
  const LoopPosteriors p = loop_posteriors(set, bigram, s.utterance.features, {}, 1.0);
  int agree = 0;
  for (Eigen::Index t = 0; t < p.gamma.rows(); ++t) {
    EXPECT_NEAR(p.gamma.row(t).sum(), 1.0, 1e-9);
    Eigen::Index g = 0;
    p.gamma.row(t).maxCoeff(&g);
    agree += p.state[static_cast<std::size_t>(g)] == best[static_cast<std::size_t>(t)] ? 1 : 0;
  }
  EXPECT_GE(agree, 0.95 * static_cast<double>(p.gamma.rows()));
  // A smaller scale spreads them: the best state's share falls.
  const LoopPosteriors flat = loop_posteriors(set, bigram, s.utterance.features, {}, 0.05);
  EXPECT_LT(flat.gamma.rowwise().maxCoeff().mean(), p.gamma.rowwise().maxCoeff().mean());
  EXPECT_THROW(loop_posteriors(set, bigram, s.utterance.features, {}, 0.0), Error);
  EXPECT_THROW(loop_posteriors(set, bigram, Eigen::MatrixXf(0, set.dimension()), {}, 1.0), Error);
}

TEST(PhoneBigram, SmoothedAndNormalised) {
  const PhoneBigram b = PhoneBigram::train({{0, 1, 0, 1}, {0, 1}}, 3);
  for (int prev : {PhoneBigram::kBoundary, 0, 1, 2}) {
    double sum = std::exp(b.log_prob(prev, PhoneBigram::kBoundary));
    for (int q = 0; q < 3; ++q) sum += std::exp(b.log_prob(prev, q));
    EXPECT_NEAR(sum, 1.0, 1e-9) << "previous " << prev;
  }
  EXPECT_GT(b.log_prob(0, 1), b.log_prob(0, 2));
  EXPECT_GT(b.log_prob(0, 2), kLogZero);  // unseen pairs keep some probability
}

}  // namespace
}  // namespace speechface::hmm
