#include "hmm/mmf.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "hmm/synthetic_test_data.h"
#include "testing.h"

namespace speechface::hmm {
namespace {

// An MMF the way HTK's tools write one after HHEd tied the silences (TI) and HERest ran:
// mixed-case keywords, options glued together, a shared transition and a shared state,
// a two-component state, GCONST left out on one Gaussian.
constexpr const char* kHtkStyle = R"(~o
<HMMSETID> "monophones"
<STREAMINFO> 1 2
<VECSIZE> 2<NULLD><MFCC_D_A_0><DIAGC>
~v "varFloor1"
<VARIANCE> 2
 1.0e-02 2.0e-02
~t "shared_tp"
<TRANSP> 3
 0.0 1.0 0.0
 0.0 0.7 0.3
 0.0 0.0 0.0
~s "silst"
<Mean> 2
 0.5 -0.5
<Variance> 2
 1.0 2.0
<GConst> 3.5
~h "sil"
<BeginHMM>
<NumStates> 3
<State> 2
~s "silst"
~t "shared_tp"
<EndHMM>
~h "a"
<BEGINHMM>
<NUMSTATES> 3
<STATE> 2
<NUMMIXES> 2
<MIXTURE> 1 4.0e-01
<MEAN> 2
 1.0 2.0
<VARIANCE> 2
 1.0 1.0
<MIXTURE> 2 6.0e-01
<MEAN> 2
 -1.0 -2.0
<VARIANCE> 2
 0.5 0.5
<GCONST> 2.0
<TRANSP> 3
 0.0 1.0 0.0
 0.0 0.6 0.4
 0.0 0.0 0.0
<ENDHMM>
~h "sp"
<BEGINHMM>
<NUMSTATES> 3
<STATE> 2
~s "silst"
~t "shared_tp"
<ENDHMM>
)";

TEST(Mmf, ReadsHtkWrittenModelsWithMacros) {
  const HmmSet set = parse_mmf(kHtkStyle, "htk.mmf");
  EXPECT_EQ(set.dimension(), 2);
  EXPECT_EQ(set.parameter_kind, "MFCC_D_A_0");
  ASSERT_EQ(set.model_count(), 3);
  EXPECT_EQ(set.model_name(1), "a");
  EXPECT_DOUBLE_EQ(set.variance_floor[1], 0.02);
  // Tied: sil and sp share one state and one transition matrix.
  EXPECT_EQ(set.model(0).states[0], set.model(2).states[0]);
  EXPECT_EQ(set.model(0).transition, set.model(2).transition);
  EXPECT_EQ(set.states()[set.model(0).states[0]].macro, "silst");
  EXPECT_DOUBLE_EQ(set.states()[set.model(0).states[0]].gmm.components[0].gconst, 3.5);
  const Gmm& a = set.states()[set.model(1).states[0]].gmm;
  ASSERT_EQ(a.size(), 2);
  EXPECT_DOUBLE_EQ(a.weights[1], 0.6);
  EXPECT_DOUBLE_EQ(a.components[1].mean[1], -2.0);
  // GCONST absent on the first component: computed from the variances.
  Gaussian expected = a.components[0];
  expected.update_gconst();
  EXPECT_DOUBLE_EQ(a.components[0].gconst, expected.gconst);
  EXPECT_DOUBLE_EQ(set.transitions()[set.model(1).transition].probs(1, 2), 0.4);
}

TEST(Mmf, WriteReadWriteIsByteIdentical) {
  // Parameters with full double precision, as training leaves them.
  HmmSet set = testdata::true_models(25);
  for (std::size_t s = 0; s < set.states().size(); ++s) {
    Gmm& g = set.state(static_cast<int>(s)).gmm;
    split_mixtures(g, 3);
    g.weights = {0.123456789, 0.5, 1.0 - 0.623456789};
    for (auto& c : g.components) {
      c.variance *= 1.0 / 3.0;
      c.update_gconst();
    }
  }
  set.variance_floor = Eigen::VectorXd::Constant(25, 0.01 / 3.0);
  set.transition(0).probs(1, 1) = 2.0 / 3.0;
  set.transition(0).probs(1, 2) = 1.0 / 3.0;
  const std::string first = format_mmf(set);
  testing::TempDir dir;
  write_mmf(dir.path() / "hmmdefs.mmf", set);
  const HmmSet back = read_mmf(dir.path() / "hmmdefs.mmf");
  EXPECT_EQ(format_mmf(back), first);
  EXPECT_EQ(back.model_count(), set.model_count());

  // The same holds for a file with shared macros.
  const std::string htk = format_mmf(parse_mmf(kHtkStyle, "htk.mmf"));
  EXPECT_EQ(format_mmf(parse_mmf(htk, "again.mmf")), htk);
  EXPECT_NE(htk.find("~s \"silst\""), std::string::npos);
  EXPECT_NE(htk.find("~t \"shared_tp\""), std::string::npos);
}

std::string error_of(const std::string& text) {
  try {
    parse_mmf(text, "bad.mmf");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Mmf, BadInputNamesTheLineAndWhatWasExpected) {
  const std::string head = "~o\n<VECSIZE> 2<NULLD><USER><DIAGC>\n";
  EXPECT_EQ(error_of(head + "~h \"a\"\n<BEGINHMM>\n<NUMSTATES> 3\n<STATE> 2\n<MEAN> 3\n"),
            "bad.mmf:7:8: expected vector size 2 (from <VECSIZE>), found \"3\"");
  EXPECT_NE(error_of(head + "~h \"a\"\n<BEGINHMM>\n<NUMSTATES> 3\n<STATE> 2\n~s \"nope\"\n")
                .find("bad.mmf:7:4: expected a ~s macro defined earlier"),
            std::string::npos);
  EXPECT_NE(error_of(head + "~h \"a\"\n<BEGINHMM>\n<NUMSTATES> 3\n<STATE> 2\n<MEAN> 2\n 1 x\n").find("bad.mmf:8:4"),
            std::string::npos);
  EXPECT_NE(error_of("<MEAN> 2\n").find("bad.mmf:1:1: expected a macro"), std::string::npos);
  EXPECT_NE(error_of(head + "~h \"a\"\n<BEGINHMM>\n<NUMSTATES> 3\n<STATE> 2\n<MEAN> 2\n 1 2\n<VARIANCE> 2\n 1 -1\n")
                .find("positive variances"),
            std::string::npos);
  // Issue 19: NaN variances, means and weights were accepted and changed the recognised phones.
  for (const char* body : {"<MEAN> 2\n 1 2\n<VARIANCE> 2\n 1 nan\n", "<MEAN> 2\n nan 2\n<VARIANCE> 2\n 1 1\n",
                           "<MEAN> 2\n 1 2\n<VARIANCE> 2\n 1 inf\n"}) {
    const std::string m = error_of(head + "~h \"a\"\n<BEGINHMM>\n<NUMSTATES> 3\n<STATE> 2\n" + body +
                                   "<TRANSP> 3\n 0 1 0\n 0 0.5 0.5\n 0 0 0\n<ENDHMM>\n");
    EXPECT_NE(m.find("bad.mmf"), std::string::npos) << body << " -> " << m;
    EXPECT_TRUE(m.find("finite") != std::string::npos || m.find("positive") != std::string::npos) << body << " -> " << m;
  }
  EXPECT_NE(error_of("").find("no <VECSIZE>"), std::string::npos);
  EXPECT_THROW(read_mmf("/nonexistent/hmmdefs"), Error);
}

// Inputs the fuzzer found (tests/fuzz/regressions/mmf/, docs/reliability.md), each now a
// clear error instead of undefined behaviour or an absurd allocation.
TEST(Mmf, FuzzFindingsAreClearErrors) {
  const std::filesystem::path dir = std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "tests/fuzz/regressions/mmf";
  // <STREAMINFO> 1 25028650e+02: a vector size beyond int was converted unchecked (UBSan).
  const std::string m = testing::error_message([&] { read_mmf(dir / "vecsize_beyond_int.mmf"); });
  EXPECT_NE(m.find("vecsize_beyond_int.mmf:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("the stream's vector size in 1..4096"), std::string::npos) << m;
}

}  // namespace
}  // namespace speechface::hmm
