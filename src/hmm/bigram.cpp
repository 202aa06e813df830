#include "hmm/bigram.h"

#include <cmath>

#include "core/error.h"
#include "hmm/hmm_set.h"

namespace speechface::hmm {

PhoneBigram PhoneBigram::train(const std::vector<std::vector<int>>& sequences, int n, double discount) {
  // Row n is <s>, column n is </s>.
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(n + 1, n + 1);
  Eigen::VectorXd unigram = Eigen::VectorXd::Zero(n + 1);
  for (const auto& seq : sequences) {
    int prev = n;
    for (int m : seq) {
      if (m < 0 || m >= n) throw Error("phone bigram: model index out of range");
      counts(prev, m) += 1.0;
      unigram[m] += 1.0;
      prev = m;
    }
    counts(prev, n) += 1.0;
    unigram[n] += 1.0;
  }
  const Eigen::VectorXd p_uni = (unigram.array() + 1.0) / (unigram.sum() + static_cast<double>(n + 1));
  PhoneBigram b;
  b.log_probs_.resize(n + 1, n + 1);
  for (int v = 0; v <= n; ++v) {
    const double total = counts.row(v).sum();
    const double types = static_cast<double>((counts.row(v).array() > 0.0).count());
    for (int w = 0; w <= n; ++w) {
      const double p = total > 0.0 ? std::max(counts(v, w) - discount, 0.0) / total + discount * types / total * p_uni[w]
                                   : p_uni[w];
      b.log_probs_(v, w) = std::log(p);
    }
  }
  return b;
}

PhoneBigram PhoneBigram::uniform(int n) {
  PhoneBigram b;
  b.log_probs_ = Eigen::MatrixXd::Constant(n + 1, n + 1, -std::log(static_cast<double>(n + 1)));
  return b;
}

double PhoneBigram::log_prob(int previous, int next) const {
  const int n = model_count();
  return log_probs_(previous == kBoundary ? n : previous, next == kBoundary ? n : next);
}

nlohmann::json PhoneBigram::to_json(const HmmSet& set) const {
  nlohmann::json j;
  j["phones"] = nlohmann::json::array();
  for (int m = 0; m < model_count(); ++m) j["phones"].push_back(set.model_name(m));
  j["rows"] = "previous phone (last row: utterance start <s>)";
  j["columns"] = "next phone (last column: utterance end </s>)";
  j["log_probs"] = nlohmann::json::array();
  for (Eigen::Index r = 0; r < log_probs_.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < log_probs_.cols(); ++c) row.push_back(log_probs_(r, c));
    j["log_probs"].push_back(row);
  }
  return j;
}

PhoneBigram PhoneBigram::from_json(const nlohmann::json& j, const HmmSet& set, const std::string& file) {
  try {
    const auto& phones = j.at("phones");
    const auto& rows = j.at("log_probs");
    const int n = static_cast<int>(phones.size());
    if (n != set.model_count())
      fail_in_file(file, "\"phones\" lists " + std::to_string(n) + " phones but the HMM set has " +
                             std::to_string(set.model_count()));
    // Our index for each of the file's phones.
    std::vector<int> index(static_cast<std::size_t>(n + 1), n);
    for (int i = 0; i < n; ++i) {
      const std::string name = phones[static_cast<std::size_t>(i)].get<std::string>();
      index[static_cast<std::size_t>(i)] = set.find(name);
      if (index[static_cast<std::size_t>(i)] < 0) fail_in_file(file, "phone \"" + name + "\" has no HMM");
      for (int k = 0; k < i; ++k)
        if (index[static_cast<std::size_t>(k)] == index[static_cast<std::size_t>(i)])
          fail_in_file(file, "\"phones\" lists \"" + name + "\" twice (at index " + std::to_string(k) + " and " +
                                 std::to_string(i) + "); expected every HMM once");
    }
    if (static_cast<int>(rows.size()) != n + 1) fail_in_file(file, "\"log_probs\" needs " + std::to_string(n + 1) + " rows");
    PhoneBigram b;
    b.log_probs_.resize(n + 1, n + 1);
    for (int r = 0; r <= n; ++r) {
      const auto& row = rows[static_cast<std::size_t>(r)];
      if (static_cast<int>(row.size()) != n + 1)
        fail_in_file(file, "\"log_probs\" row " + std::to_string(r + 1) + " needs " + std::to_string(n + 1) + " numbers");
      for (int c = 0; c <= n; ++c) {
        const double v = row[static_cast<std::size_t>(c)].get<double>();
        if (!(v <= 0))
          fail_in_file(file, "\"log_probs\" row " + std::to_string(r + 1) + " column " + std::to_string(c + 1) +
                                 ": expected a log-probability <= 0, got " + std::to_string(v));
        b.log_probs_(index[static_cast<std::size_t>(r)], index[static_cast<std::size_t>(c)]) = v;
      }
    }
    return b;
  } catch (const nlohmann::json::exception& e) {
    fail_in_file(file, std::string("bad phone bigram: ") + e.what());
  }
}

}  // namespace speechface::hmm
