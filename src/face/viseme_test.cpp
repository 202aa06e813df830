#include "face/viseme.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace speechface::face {
namespace {

// Appended piecewise: GCC 12 warns falsely (-Wrestrict) on `"p" + std::to_string(i)`.
std::string numbered(const char* prefix, int i) {
  std::string s = prefix;
  s += std::to_string(i);
  return s;
}

TEST(Viseme, TertilesSplitTheSortedSpeechMeansInEqualThirds) {
  std::map<PhoneState, double> means;
  const char* phones[] = {"a", "i", "u"};
  // 9 speech (phone, state) means, 1..9, given out of order; silence far below.
  const double values[3][3] = {{9, 1, 5}, {2, 8, 4}, {6, 3, 7}};
  for (int p = 0; p < 3; ++p)
    for (int s = 0; s < 3; ++s) means[{phones[p], s}] = values[p][s];
  for (int s = 0; s < 3; ++s) means[{"sil", s}] = -20.0 - s;
  const VisemeClasses v = assign_visemes(means, {"sil"}, VisemeRule::tertiles);
  EXPECT_DOUBLE_EQ(v.thresholds[0], 3.5);
  EXPECT_DOUBLE_EQ(v.thresholds[1], 6.5);
  for (const auto& [key, value] : means) {
    const int expected = value < 3.5 ? 0 : value < 6.5 ? 1 : 2;
    EXPECT_EQ(v.of(key.first, key.second), expected) << key.first << key.second;
  }
  EXPECT_EQ(v.of("sil", 1), 0);
  EXPECT_EQ(v.of("never-seen", 0), v.classify(0.0));
  EXPECT_EQ(v.classify(0.0), 0);
}

TEST(Viseme, TertilesOfUnevenCounts) {
  std::map<PhoneState, double> means;
  for (int i = 0; i < 7; ++i) means[{numbered("p", i), 0}] = i;  // 0..6
  const VisemeClasses v = assign_visemes(means, {}, VisemeRule::tertiles);
  // floor(3 i / 7): 0 0 0 1 1 2 2
  EXPECT_DOUBLE_EQ(v.thresholds[0], 2.5);
  EXPECT_DOUBLE_EQ(v.thresholds[1], 4.5);
}

TEST(Viseme, KMeansFollowsTheGapsTertilesDoNot) {
  std::map<PhoneState, double> means;
  const double values[] = {0, 0.1, 0.2, 5, 5.1, 9, 9.1, 9.2, 9.3, 9.4};
  for (int i = 0; i < 10; ++i) means[{numbered("p", i), 0}] = values[i];
  const VisemeClasses k = assign_visemes(means, {}, VisemeRule::kmeans);
  EXPECT_DOUBLE_EQ(k.thresholds[0], 2.6);
  EXPECT_DOUBLE_EQ(k.thresholds[1], 7.05);
  const VisemeClasses t = assign_visemes(means, {}, VisemeRule::tertiles);
  // Sorted index i goes to class floor(3 i / 10): 4 | 3 | 3 values, cutting through the clusters.
  EXPECT_DOUBLE_EQ(t.thresholds[0], 5.05);
  EXPECT_DOUBLE_EQ(t.thresholds[1], 9.15);
}

TEST(Viseme, NeedsThreeSpeechStatesAndKnownRules) {
  std::map<PhoneState, double> means{{{"a", 0}, 1.0}, {{"a", 1}, 2.0}, {{"sil", 0}, 0.0}};
  EXPECT_THROW(assign_visemes(means, {"sil"}, VisemeRule::tertiles), Error);
  EXPECT_EQ(parse_viseme_rule("kmeans"), VisemeRule::kmeans);
  EXPECT_STREQ(to_string(parse_viseme_rule("tertiles")), "tertiles");
  EXPECT_THROW(parse_viseme_rule("quartiles"), Error);
}

}  // namespace
}  // namespace speechface::face
