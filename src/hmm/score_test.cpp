#include "hmm/score.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "testing.h"

namespace speechface::hmm {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// Every expected count below was worked out by hand from the HTK costs (substitution 10,
// deletion 7, insertion 7), not by running this code.
struct Expect {
  const char* ref;
  const char* hyp;
  int h, s, d, i;
};

TEST(Score, HandWorkedAlignments) {
  const Expect cases[] = {
      {"a b c", "a b c", 3, 0, 0, 0},
      {"a b c d", "a x c d", 3, 1, 0, 0},
      {"a b c", "a c", 2, 0, 1, 0},
      {"a b", "a x b", 2, 0, 0, 1},
      {"a b", "a c", 1, 1, 0, 0},  // one substitution (10) beats a deletion + insertion (14)
      {"a b c", "", 0, 0, 3, 0},
      {"AH B K D", "AH P D EH", 2, 1, 1, 1},  // 24 against 30 for three substitutions
      // 6 hits, hh deleted, aa and the second er inserted: 7 + 14 = 21; any alignment
      // without the deletion needs 3 substitutions and an insertion (37).
      {"sh iy hh ae d y er", "sh iy ae d aa y er er", 6, 0, 1, 2},
      {"a b c d e", "e d c b a", 1, 4, 0, 0},  // 40 against 56 for (c hit) + 4 del + 4 ins
  };
  for (const Expect& e : cases) {
    const ScoreResult r = score_sequences(words(e.ref), words(e.hyp));
    const std::string what = std::string(e.ref) + " | " + e.hyp;
    EXPECT_EQ(r.n, static_cast<int>(words(e.ref).size())) << what;
    EXPECT_EQ(r.correct, e.h) << what;
    EXPECT_EQ(r.substitutions, e.s) << what;
    EXPECT_EQ(r.deletions, e.d) << what;
    EXPECT_EQ(r.insertions, e.i) << what;
  }
}

TEST(Score, PercentagesAsHResults) {
  const ScoreResult r = score_sequences(words("sh iy hh ae d y er"), words("sh iy ae d aa y er er"));
  EXPECT_NEAR(r.percent_correct(), 100.0 * 6 / 7, 1e-9);  // 85.71
  EXPECT_NEAR(r.accuracy(), 100.0 * (6 - 2) / 7, 1e-9);   // 57.14: insertions count against Acc only
  const ScoreResult empty = score_sequences({}, words("a"));
  EXPECT_EQ(empty.insertions, 1);
  EXPECT_EQ(empty.percent_correct(), 0.0);  // no reference: 0, not NaN
}

TEST(Score, JsonHasThePercentagesAndTheCounts) {
  const nlohmann::json j = score_sequences(words("sh iy hh ae d y er"), words("sh iy ae d aa y er er")).to_json();
  EXPECT_EQ(j.at("n"), 7);
  EXPECT_NEAR(j.at("correct").get<double>(), 100.0 * 6 / 7, 1e-9);
  EXPECT_NEAR(j.at("accuracy").get<double>(), 100.0 * (6 - 2) / 7, 1e-9);
  EXPECT_EQ(j.at("substitutions"), 0);
  EXPECT_EQ(j.at("deletions"), 1);
  EXPECT_EQ(j.at("insertions"), 2);
  EXPECT_EQ(j.size(), 6u);
}

TEST(Score, NormalisationFoldsStressDropsSilenceAndCountsPhonesOnce) {
  const std::vector<Label> labels = {{0, 1, "silB"}, {1, 2, "AH0", 0}, {2, 3, "AH0", 1}, {3, 4, "AH0", 2},
                                     {4, 5, "AH1", 0}, {5, 6, "AH1", 1}, {6, 7, "sp", 0},  {7, 8, "B"},
                                     {8, 9, "spn"},    {9, 10, "sil"}};
  EXPECT_EQ(normalise_for_scoring(labels), words("AH AH B"));
  EXPECT_EQ(normalise_for_scoring({{-1, -1, "pau"}, {-1, -1, "a"}}, {"pau"}), words("a"));
}

fs::path write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

TEST(ScoreFolders, MatchesFilesByStemAcrossFormats) {
  testing::TempDir dir;
  const fs::path ref = dir.path() / "ref", hyp = dir.path() / "hyp";
  write(ref / "u1.txt", "sil AH0 B K sp D sil\n");
  write(ref / "u2.lab", "0 10 sil\n10 20 T\n20 30 UW1\n30 40 sil\n");
  write(hyp / "u1.lab", "0 1 sil\n1 2 AH1\n2 3 P\n3 4 D\n4 5 EH\n");  // H2 S1 D1 I1 (by hand)
  write(hyp / "u2.txt", "T UW\n");                                       // H2
  write(hyp / "unrelated.txt", "x y z\n");                               // no reference: not scored
  const FolderScore score = score_folders(ref, hyp);
  EXPECT_EQ(score.files, 2);
  EXPECT_EQ(score.total.n, 6);
  EXPECT_EQ(score.total.correct, 4);
  EXPECT_EQ(score.total.substitutions, 1);
  EXPECT_EQ(score.total.deletions, 1);
  EXPECT_EQ(score.total.insertions, 1);
}

TEST(ScoreFolders, MissingHypothesisIsNamed) {
  testing::TempDir dir;
  const fs::path ref = dir.path() / "ref", hyp = dir.path() / "hyp";
  write(ref / "u1.txt", "a\n");
  write(ref / "LJ050-0001.txt", "a\n");
  write(hyp / "u1.lab", "a\n");
  try {
    score_folders(ref, hyp);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((hyp / "LJ050-0001.lab").string()), std::string::npos) << e.what();
  }
  fs::create_directories(dir.path() / "none");
  EXPECT_THROW(score_folders(dir.path() / "none", hyp), Error);
  EXPECT_THROW(score_folders(ref, dir.path() / "nowhere"), Error);
  write(hyp / "u1.txt", "a\n");  // u1.lab and u1.txt: which one?
  write(hyp / "LJ050-0001.lab", "a\n");
  EXPECT_THROW(score_folders(ref, hyp), Error);
}

}  // namespace
}  // namespace speechface::hmm
