// Diagonal-covariance Gaussian mixtures: the output density of one HMM state.
// Everything is in the log domain; parameters are double so that a model written as
// text (%e, 7 significant digits) reads back to the very same numbers.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace speechface::hmm {

inline constexpr double kLogZero = -std::numeric_limits<double>::infinity();

// log(exp(a) + exp(b)) without overflow; kLogZero is the identity.
double log_add(double a, double b);

struct Gaussian {
  Eigen::VectorXd mean;
  Eigen::VectorXd variance;  // diagonal
  double gconst = 0.0;       // HTK's GCONST: log((2 pi)^D * prod(variance))
  void update_gconst();      // call after changing `variance`
  double log_density(const float* x) const;
};

struct Gmm {
  std::vector<double> weights;  // sum to 1
  std::vector<Gaussian> components;
  int size() const { return static_cast<int>(components.size()); }
  double log_likelihood(const float* x) const;  // log sum_m w_m N(x; m)
};

// Splits the heaviest component until `target` components exist (HHEd "MU"): the two
// halves share the weight and move their means +-0.2 standard deviations apart.
void split_mixtures(Gmm& gmm, int target);

// A Gmm set flattened for fast scoring (float, contiguous, precomputed 1/var and
// log-weight constants). Built once per model, shared read-only between threads.
class GmmScorer {
 public:
  GmmScorer() = default;
  explicit GmmScorer(const std::vector<Gmm>& gmms);
  int dimension() const { return dim_; }
  // log b_s(x) for state `s`.
  double log_likelihood(int s, const float* x) const;
  // Per-component log(w_m N(x; m)) into `out` (size = component count); returns their log-sum.
  double component_log_likelihoods(int s, const float* x, std::vector<double>& out) const;

 private:
  int dim_ = 0;
  std::vector<int> first_;        // first component of each state (size states + 1)
  std::vector<float> mean_, inv_var_;
  std::vector<double> constant_;  // log w - gconst / 2
};

}  // namespace speechface::hmm
