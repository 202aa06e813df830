#include "face/mapping.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "face/synthesis.h"

namespace speechface::face {
namespace {

// One frame per state: phone instances of 3 frames, weights = the given value per phone.
AlignedUtterance utterance(const std::vector<std::pair<std::string, double>>& phones) {
  AlignedUtterance u;
  std::vector<double> w;
  for (const auto& [name, value] : phones)
    for (int s = 0; s < 3; ++s) {
      u.phone.push_back(name);
      u.state.push_back(s);
      w.push_back(value);
    }
  u.weights = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  return u;
}

TEST(Mapping, SegmentsStartAtANewPhoneOrAStateGoingBack) {
  const std::vector<std::string> phone{"sil", "sil", "a", "a", "a", "a", "a", "a", "a", "i"};
  const std::vector<int> state{0, 2, 0, 1, 1, 2, 0, 1, 2, 0};
  const std::vector<Segment> s = segment_frames(phone, state);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].phone, "sil");
  EXPECT_EQ(s[1].begin, 2);
  EXPECT_EQ(s[1].end, 6);
  EXPECT_EQ(s[1].last_state, 2);
  EXPECT_EQ(s[2].begin, 6);  // "a a" twice in a row: the state went back to 0
  EXPECT_EQ(s[2].first_state, 0);
  EXPECT_EQ(s[3].phone, "i");
  EXPECT_THROW(segment_frames({"a"}, {0, 1}), Error);
  EXPECT_THROW(segment_frames({"a"}, {-1}), Error);
}

TEST(Mapping, DynamicFeaturesRepeatTheEdges) {
  Eigen::MatrixXd w(4, 1);
  w << 1, 2, 4, 8;
  const Eigen::MatrixXd d = dynamic_features(w);
  ASSERT_EQ(d.cols(), 3);
  EXPECT_DOUBLE_EQ(d(0, 1), 0.5);   // 0.5 (2 - 1)
  EXPECT_DOUBLE_EQ(d(1, 1), 1.5);   // 0.5 (4 - 1)
  EXPECT_DOUBLE_EQ(d(3, 1), 2.0);   // 0.5 (8 - 4)
  EXPECT_DOUBLE_EQ(d(0, 2), 1.0);   // 2 - 2 + 1
  EXPECT_DOUBLE_EQ(d(2, 2), 2.0);   // 8 - 8 + 2
  EXPECT_DOUBLE_EQ(d(3, 2), -4.0);  // 8 - 16 + 4
}

// Three speech phones whose PCA1 puts them in visemes 0, 1 and 2; silence at the closed mouth.
std::vector<AlignedUtterance> context_training_set() {
  return {utterance({{"sil", 0}, {"A", 0}, {"B", 5}, {"sil", 0}}),
          utterance({{"sil", 0}, {"C", 10}, {"A", 0}, {"sil", 0}})};
}

TEST(Mapping, VisemesAndMeansOfTheCraftedSet) {
  const MappingTables t = train_mapping(context_training_set(), MappingOptions{});
  EXPECT_EQ(t.visemes.of("A", 1), 0);
  EXPECT_EQ(t.visemes.of("B", 1), 1);
  EXPECT_EQ(t.visemes.of("C", 1), 2);
  EXPECT_EQ(t.visemes.of("sil", 2), 0);
  EXPECT_EQ(t.v.at({"A", 1, -1, -1}).count, 2);
  EXPECT_DOUBLE_EQ(t.v.at({"B", 0, -1, -1}).mean(0), 5.0);
  EXPECT_EQ(t.sv.at({"A", 0, -1, 1}).count, 1);             // A before B
  EXPECT_EQ(t.psv.at({"A", 2, 2, 0}).count, 1);             // C A sil
  EXPECT_EQ(t.psv.at({"sil", 0, 0, 0}).count, 2);           // leading sil before A, trailing sil after A
  EXPECT_EQ(t.psv.count({"A", 0, 0, 0}), 0u);
  EXPECT_EQ(t.fallback.count, 24);
  EXPECT_TRUE(t.fallback.mean.isZero());
}

Synthesis run_crafted_sequence(const MappingTables& t, Method m) {
  const AlignedUtterance probe = utterance({{"sil", 0}, {"A", 0}, {"B", 0}, {"C", 0}, {"X", 0}, {"sil", 0}});
  return synthesize_detailed(t, probe.phone, probe.state, m);
}

TEST(Mapping, BackoffCountsAreExactOnACraftedContextSet) {
  const MappingTables t = train_mapping(context_training_set(), MappingOptions{});
  // sil(0,0): PSV seen | A(0,1): PSV seen | B(0,2): PSV and SV unseen -> V |
  // C(1,0): PSV unseen, SV(C, 0) seen -> SV | X: unknown phone -> fallback | sil(0,0): PSV seen.
  const Synthesis psv = run_crafted_sequence(t, Method::psv);
  EXPECT_EQ(psv.level_counts, (std::array<int, 4>{9, 3, 3, 3}));
  const BackoffLevel expected[] = {BackoffLevel::psv, BackoffLevel::psv, BackoffLevel::v,
                                   BackoffLevel::sv,  BackoffLevel::fallback, BackoffLevel::psv};
  for (int i = 0; i < 18; ++i) EXPECT_EQ(psv.track[i].level, expected[i / 3]) << "frame " << i;
  EXPECT_EQ(psv.track[6].prev_viseme, 0);  // B after A
  EXPECT_EQ(psv.track[6].next_viseme, 2);  // B before C
  EXPECT_EQ(psv.track[9].next_viseme, 0);  // C before the unknown X: the closed mouth's class
  EXPECT_DOUBLE_EQ(psv.weights(7, 0), 5.0);   // B from V
  EXPECT_DOUBLE_EQ(psv.weights(9, 0), 10.0);  // C from SV
  EXPECT_DOUBLE_EQ(psv.weights(12, 0), 0.0);  // X: closed mouth

  const Synthesis sv = run_crafted_sequence(t, Method::sv);
  EXPECT_EQ(sv.level_counts, (std::array<int, 4>{0, 12, 3, 3}));
  const Synthesis v = run_crafted_sequence(t, Method::v);
  EXPECT_EQ(v.level_counts, (std::array<int, 4>{0, 0, 15, 3}));
}

TEST(Mapping, MinCountMakesRareContextsBackOff) {
  MappingOptions options;
  options.min_count = 2;
  const MappingTables t = train_mapping(context_training_set(), options);
  // Only sil's PSV(0,0) and A's V have 2 frames per state; B and C were seen once.
  const Synthesis psv = run_crafted_sequence(t, Method::psv);
  EXPECT_EQ(psv.level_counts, (std::array<int, 4>{6, 0, 3, 9}));
}

TEST(Mapping, ClosedMouthSilencePolicyZeroesSilence) {
  std::vector<AlignedUtterance> set{utterance({{"sil", 2}, {"A", 0}, {"B", 5}, {"C", 10}, {"sp", 3}})};
  MappingOptions options;
  options.silence_phones = {"sil", "sp", "silE"};
  const MappingTables own = train_mapping(set, options);
  EXPECT_DOUBLE_EQ(own.v.at({"sp", 1, -1, -1}).mean(0), 3.0);
  options.silence = SilencePolicy::closed_mouth;
  const MappingTables closed = train_mapping(set, options);
  EXPECT_TRUE(closed.v.at({"sp", 1, -1, -1}).mean.isZero());
  EXPECT_TRUE(closed.psv.at({"sil", 0, 0, 0}).mean.isZero());
  EXPECT_EQ(closed.visemes.of("sp", 0), closed.visemes.classify(0.0));
  // A silence phone never seen in training is still the closed mouth.
  const Eigen::MatrixXd w = synthesize(closed, {"sil", "silE"}, {0, 0}, Method::psv);
  EXPECT_TRUE(w.isZero());
}

TEST(Mapping, ShrinkageMovesARareContextToItsParentAndKeepsAFrequentOne) {
  // A hand-made table: V parent at mean 0, an SV child seen once at 10, another seen 1000
  // times at 10; shrinkage of 30 frames.
  MappingTables t;
  t.components = 1;
  auto stats = [](int count, double mean) {
    ParameterStats s;
    s.count = count;
    s.mean = Eigen::VectorXd::Constant(3, mean);
    s.variance = Eigen::VectorXd::Constant(3, 1.0);
    return s;
  };
  t.v[{"a", 0, -1, -1}] = stats(1001, 0.0);
  t.sv[{"a", 0, -1, 1}] = stats(1, 10.0);
  t.sv[{"a", 0, -1, 2}] = stats(1000, 10.0);
  t.psv[{"a", 0, 0, 1}] = stats(1, -5.0);
  t.shrinkage = 30;
  const MappingTables s = shrunk_tables(t);
  const double once = s.sv.at({"a", 0, -1, 1}).mean[0], often = s.sv.at({"a", 0, -1, 2}).mean[0];
  EXPECT_NEAR(once, 10.0 / 31.0, 1e-12);     // (1 x 10 + 30 x 0) / 31: almost the parent
  EXPECT_NEAR(often, 10000.0 / 1030.0, 1e-12);  // stays near its own 10
  EXPECT_LT(std::abs(once), 0.05 * 10.0);
  EXPECT_GT(often, 0.97 * 10.0);
  // PSV shrinks towards the shrunk SV, not the raw one.
  EXPECT_NEAR(s.psv.at({"a", 0, 0, 1}).mean[0], (-5.0 + 30 * once) / 31.0, 1e-12);
  // The rare entry's spread now includes its distance from the parent.
  EXPECT_GT(s.sv.at({"a", 0, -1, 1}).variance[0], 1.0);
  EXPECT_EQ(s.v, t.v);  // V is the root
  t.shrinkage = 0;
  EXPECT_EQ(shrunk_tables(t).sv, t.sv);  // no shrinkage: the plain tables
  // A method's own shrinkage wins over the shared one; others keep the shared one.
  t.shrinkage = 3;
  t.method_shrinkage["psv-map"] = 1000;
  EXPECT_EQ(t.shrinkage_of("psv-map"), 1000);
  EXPECT_EQ(t.shrinkage_of("sv-map"), 3);
  EXPECT_NEAR(shrunk_tables(t, t.shrinkage_of("psv-map")).sv.at({"a", 0, -1, 1}).mean[0], 10.0 / 1001.0, 1e-12);
  // Each level its own prior: SV at 30, PSV at "no PSV contexts" -> every PSV entry is its
  // shrunk SV parent, so psv-map can never do worse than sv-map by overfitting PSV.
  const MappingTables two = shrunk_tables(t, 30, kNoPsvContexts);
  EXPECT_NEAR(two.sv.at({"a", 0, -1, 1}).mean[0], 10.0 / 31.0, 1e-12);
  EXPECT_NEAR(two.psv.at({"a", 0, 0, 1}).mean[0], two.sv.at({"a", 0, -1, 1}).mean[0], 1e-6);
}

TEST(Mapping, VariancesAreFlooredAndPositive) {
  const MappingTables t = train_mapping(context_training_set(), MappingOptions{});
  for (const auto* table : {&t.v, &t.sv, &t.psv})
    for (const auto& [key, stats] : *table) {
      ASSERT_EQ(stats.variance.size(), 3);
      EXPECT_TRUE((stats.variance.array() > 0).all()) << key.phone;
    }
}

TEST(Mapping, RejectsInconsistentUtterances) {
  std::vector<AlignedUtterance> set = context_training_set();
  set[1].state.pop_back();
  try {
    train_mapping(set, MappingOptions{});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("utterance 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(train_mapping({}, MappingOptions{}), Error);
  set = context_training_set();
  set[0].weights(2, 0) = std::nan("");
  EXPECT_THROW(train_mapping(set, MappingOptions{}), Error);
}

}  // namespace
}  // namespace speechface::face
