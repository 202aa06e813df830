// The paper's 3 viseme (mouth-shape) classes, from the mean PCA1 of every (phone, state)
// (METHOD.md part 6, the paper's figure 6). Class 0 has the lowest PCA1, class 2 the highest.
// How the two thresholds are chosen is documented in docs/face-model.md.
#pragma once
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace speechface::face {

inline constexpr int kVisemeClasses = 3;

enum class VisemeRule {
  tertiles,  // equal-count thirds of the sorted speech (phone, state) means (default)
  kmeans,    // exact 1-D 3-means (least squares) on the sorted speech means
};
const char* to_string(VisemeRule rule);
VisemeRule parse_viseme_rule(const std::string& name);  // "tertiles" | "kmeans"; throws Error

using PhoneState = std::pair<std::string, int>;

struct VisemeClasses {
  VisemeRule rule = VisemeRule::tertiles;
  std::array<double, 2> thresholds{0, 0};  // PCA1 < t0 -> 0, < t1 -> 1, else 2
  std::map<PhoneState, double> pca1_mean;  // every (phone, state) seen in training
  std::map<PhoneState, int> of_state;      // its class

  int classify(double pca1) const;
  // The class of a (phone, state); one never seen in training (or a missing neighbour at an
  // utterance edge) gets the class of the closed mouth, classify(0).
  int of(const std::string& phone, int state) const;
};

// pca1_mean: mean PCA1 of every (phone, state). The thresholds come from the speech entries
// only (phones not in silence_phones); every entry, silence included, is then classified by
// them. Throws Error when fewer than 3 speech entries exist.
VisemeClasses assign_visemes(const std::map<PhoneState, double>& pca1_mean,
                             const std::vector<std::string>& silence_phones, VisemeRule rule);

}  // namespace speechface::face
