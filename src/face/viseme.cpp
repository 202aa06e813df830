#include "face/viseme.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace speechface::face {

const char* to_string(VisemeRule rule) { return rule == VisemeRule::kmeans ? "kmeans" : "tertiles"; }

VisemeRule parse_viseme_rule(const std::string& name) {
  if (name == "tertiles") return VisemeRule::tertiles;
  if (name == "kmeans") return VisemeRule::kmeans;
  throw Error("unknown viseme rule '" + name + "' (expected tertiles or kmeans)");
}

int VisemeClasses::classify(double pca1) const {
  if (pca1 < thresholds[0]) return 0;
  if (pca1 < thresholds[1]) return 1;
  return 2;
}

int VisemeClasses::of(const std::string& phone, int state) const {
  const auto it = of_state.find({phone, state});
  return it != of_state.end() ? it->second : classify(0.0);
}

namespace {

// Sorted indices [0, b1) | [b1, b2) | [b2, n): the two split points of each rule.
std::array<std::size_t, 2> tertile_splits(std::size_t n) {
  // Element i (0-based, sorted) goes to class floor(3 i / n): the first index of class c is ceil(c n / 3).
  return {(n + 2) / 3, (2 * n + 2) / 3};
}

// Exact 1-D k-means for k = 3 on sorted values: the optimal clusters are contiguous, so try
// every pair of split points (O(n^2) with prefix sums; n is at most a few hundred).
std::array<std::size_t, 2> kmeans_splits(const std::vector<double>& v) {
  const std::size_t n = v.size();
  std::vector<double> s(n + 1, 0), s2(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    s[i + 1] = s[i] + v[i];
    s2[i + 1] = s2[i] + v[i] * v[i];
  }
  auto sse = [&](std::size_t a, std::size_t b) {  // [a, b)
    const double m = static_cast<double>(b - a);
    const double sum = s[b] - s[a];
    return (s2[b] - s2[a]) - sum * sum / m;
  };
  double best = std::numeric_limits<double>::infinity();
  std::array<std::size_t, 2> splits{1, 2};
  for (std::size_t b1 = 1; b1 + 1 < n; ++b1)
    for (std::size_t b2 = b1 + 1; b2 < n; ++b2) {
      const double cost = sse(0, b1) + sse(b1, b2) + sse(b2, n);
      if (cost < best - 1e-12) {  // ties: keep the first (most balanced toward low classes)
        best = cost;
        splits = {b1, b2};
      }
    }
  return splits;
}

}  // namespace

VisemeClasses assign_visemes(const std::map<PhoneState, double>& pca1_mean,
                             const std::vector<std::string>& silence_phones, VisemeRule rule) {
  std::vector<double> speech;
  for (const auto& [key, value] : pca1_mean)
    if (std::find(silence_phones.begin(), silence_phones.end(), key.first) == silence_phones.end())
      speech.push_back(value);
  if (speech.size() < static_cast<std::size_t>(kVisemeClasses))
    throw Error("viseme classes need the mean PCA1 of at least 3 speech (phone, state) pairs, got " +
                std::to_string(speech.size()));
  std::sort(speech.begin(), speech.end());
  const std::array<std::size_t, 2> splits =
      rule == VisemeRule::kmeans ? kmeans_splits(speech) : tertile_splits(speech.size());

  VisemeClasses classes;
  classes.rule = rule;
  // Thresholds halfway between the last value of a class and the first of the next.
  for (int t = 0; t < 2; ++t) classes.thresholds[t] = 0.5 * (speech[splits[t] - 1] + speech[splits[t]]);
  classes.pca1_mean = pca1_mean;
  for (const auto& [key, value] : pca1_mean) classes.of_state[key] = classes.classify(value);
  return classes;
}

}  // namespace speechface::face
