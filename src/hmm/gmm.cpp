#include "hmm/gmm.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace speechface::hmm {

double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == kLogZero) return a;
  return a + std::log1p(std::exp(b - a));
}

void Gaussian::update_gconst() {
  gconst = static_cast<double>(mean.size()) * std::log(2.0 * std::numbers::pi) + variance.array().log().sum();
}

double Gaussian::log_density(const float* x) const {
  double d2 = 0.0;
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    const double diff = static_cast<double>(x[i]) - mean[i];
    d2 += diff * diff / variance[i];
  }
  return -0.5 * (gconst + d2);
}

double Gmm::log_likelihood(const float* x) const {
  double total = kLogZero;
  for (int m = 0; m < size(); ++m)
    if (weights[m] > 0.0) total = log_add(total, std::log(weights[m]) + components[m].log_density(x));
  return total;
}

void split_mixtures(Gmm& gmm, int target) {
  while (gmm.size() < target) {
    const auto heaviest = static_cast<std::size_t>(
        std::max_element(gmm.weights.begin(), gmm.weights.end()) - gmm.weights.begin());
    Gaussian copy = gmm.components[heaviest];
    const Eigen::VectorXd offset = 0.2 * copy.variance.array().sqrt().matrix();
    gmm.components[heaviest].mean += offset;
    copy.mean -= offset;
    gmm.weights[heaviest] *= 0.5;
    gmm.weights.push_back(gmm.weights[heaviest]);
    gmm.components.push_back(std::move(copy));
  }
}

GmmScorer::GmmScorer(const std::vector<Gmm>& gmms) {
  dim_ = gmms.empty() || gmms.front().components.empty()
             ? 0
             : static_cast<int>(gmms.front().components.front().mean.size());
  first_.push_back(0);
  for (const Gmm& g : gmms) {
    for (int m = 0; m < g.size(); ++m) {
      const Gaussian& c = g.components[m];
      for (int i = 0; i < dim_; ++i) {
        mean_.push_back(static_cast<float>(c.mean[i]));
        inv_var_.push_back(static_cast<float>(1.0 / c.variance[i]));
      }
      constant_.push_back(g.weights[m] > 0.0 ? std::log(g.weights[m]) - 0.5 * c.gconst : kLogZero);
    }
    first_.push_back(first_.back() + g.size());
  }
}

namespace {
// Squared Mahalanobis distance; float is enough for 25 dims and lets the loop vectorise.
inline float weighted_distance(const float* x, const float* mean, const float* inv_var, int dim) {
  float d2 = 0.0f;
  for (int i = 0; i < dim; ++i) {
    const float diff = x[i] - mean[i];
    d2 += diff * diff * inv_var[i];
  }
  return d2;
}
}  // namespace

double GmmScorer::log_likelihood(int s, const float* x) const {
  double total = kLogZero;
  for (int c = first_[s]; c < first_[s + 1]; ++c) {
    if (constant_[c] == kLogZero) continue;
    const std::size_t off = static_cast<std::size_t>(c) * static_cast<std::size_t>(dim_);
    total = log_add(total, constant_[c] - 0.5 * static_cast<double>(weighted_distance(x, &mean_[off], &inv_var_[off], dim_)));
  }
  return total;
}

double GmmScorer::component_log_likelihoods(int s, const float* x, std::vector<double>& out) const {
  out.resize(static_cast<std::size_t>(first_[s + 1] - first_[s]));
  double total = kLogZero;
  for (int c = first_[s]; c < first_[s + 1]; ++c) {
    double v = kLogZero;
    if (constant_[c] != kLogZero) {
      const std::size_t off = static_cast<std::size_t>(c) * static_cast<std::size_t>(dim_);
      v = constant_[c] - 0.5 * static_cast<double>(weighted_distance(x, &mean_[off], &inv_var_[off], dim_));
    }
    out[static_cast<std::size_t>(c - first_[s])] = v;
    total = log_add(total, v);
  }
  return total;
}

}  // namespace speechface::hmm
