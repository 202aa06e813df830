// Phone bigram for free phone recognition: P(next | previous) over the models of an
// HmmSet plus sentence start <s> and end </s>. Interpolated absolute discounting
// (D = 0.5) backed by an add-one unigram, so unseen pairs keep a small probability.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace speechface::hmm {

class HmmSet;

class PhoneBigram {
 public:
  static constexpr int kBoundary = -1;  // <s> as `previous`, </s> as `next`

  PhoneBigram() = default;
  // `sequences` are model indices (0 .. model_count-1), each one utterance.
  static PhoneBigram train(const std::vector<std::vector<int>>& sequences, int model_count, double discount = 0.5);
  // Uniform over all models (and </s>): a plain phone loop.
  static PhoneBigram uniform(int model_count);

  int model_count() const { return static_cast<int>(log_probs_.rows()) - 1; }
  double log_prob(int previous, int next) const;

  // {"phones": [...], "log_probs": [[...]...]}: rows = previous (last row <s>),
  // columns = next (last column </s>). Models are matched by name on load.
  nlohmann::json to_json(const HmmSet& set) const;
  static PhoneBigram from_json(const nlohmann::json& j, const HmmSet& set, const std::string& file);

 private:
  Eigen::MatrixXd log_probs_;  // (n+1) x (n+1)
};

}  // namespace speechface::hmm
