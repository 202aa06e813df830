#include "hmm/adaptation.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <map>

#include "core/error.h"

namespace speechface::hmm {

namespace {

// Occupancy statistics of one Gaussian along the paths: sum of posteriors and of
// posterior-weighted observations.
struct GaussianStats {
  double occupancy = 0;
  Eigen::VectorXd sum;
};

enum Class { kSpeech = 0, kSilence = 1 };

// For each class, and for all frames together, one transform per block: rows are
// [b_i, a_i1 .. a_in] over the block's dimensions.
using BlockTransforms = std::vector<Eigen::MatrixXd>;

BlockTransforms estimate(const HmmSet& set, const std::vector<std::map<int, GaussianStats>>& stats,
                         const std::vector<int>& state_class, int which, long frames, const AdaptationOptions& o) {
  BlockTransforms out;
  for (const auto& [begin, end] : o.blocks) {
    const int n = end - begin;
    Eigen::MatrixXd w(n, n + 1);
    for (int row = 0; row < n; ++row) {
      const int i = begin + row;
      Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n + 1, n + 1);
      Eigen::VectorXd k = Eigen::VectorXd::Zero(n + 1);
      for (std::size_t s = 0; s < stats.size(); ++s) {
        if (which >= 0 && state_class[s] != which) continue;
        for (const auto& [m, st] : stats[s]) {
          const Gaussian& gauss = set.states()[s].gmm.components[static_cast<std::size_t>(m)];
          Eigen::VectorXd xi(n + 1);
          xi[0] = 1.0;
          xi.tail(n) = gauss.mean.segment(begin, n);
          const double p = 1.0 / gauss.variance[i];
          g.noalias() += (st.occupancy * p) * xi * xi.transpose();
          k.noalias() += (st.sum[i] * p) * xi;
        }
      }
      // The ridge: a prior worth ridge_frames frames at the identity transform, each
      // parameter's weight scaled by its own data term (G's diagonal), so that the bias and
      // the matrix entries are held alike whatever the features' ranges.
      const double share = o.ridge_frames / std::max<double>(1.0, static_cast<double>(frames));
      Eigen::VectorXd identity = Eigen::VectorXd::Zero(n + 1);
      identity[1 + row] = 1.0;
      const Eigen::VectorXd prior = share * g.diagonal().cwiseMax(1e-12);
      g.diagonal() += prior;
      k += prior.cwiseProduct(identity);
      w.row(row) = g.ldlt().solve(k).transpose();
      if (!w.row(row).allFinite()) w.row(row) = identity.transpose();
    }
    out.push_back(std::move(w));
  }
  return out;
}

void apply(Gaussian& g, const BlockTransforms& t, const AdaptationOptions& o) {
  Eigen::VectorXd mean = g.mean;
  for (std::size_t b = 0; b < o.blocks.size(); ++b) {
    const auto [begin, end] = o.blocks[b];
    const int n = end - begin;
    Eigen::VectorXd xi(n + 1);
    xi[0] = 1.0;
    xi.tail(n) = g.mean.segment(begin, n);
    mean.segment(begin, n) = t[b] * xi;
  }
  g.mean = mean;
}

double path_log_likelihood(const HmmSet& set, const std::vector<const Eigen::MatrixXf*>& features,
                           const std::vector<std::vector<FrameState>>& paths, long* frames) {
  double total = 0;
  long n = 0;
  for (std::size_t u = 0; u < paths.size(); ++u) {
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = *features[u];
    for (std::size_t t = 0; t < paths[u].size() && static_cast<Eigen::Index>(t) < x.rows(); ++t) {
      const FrameState& f = paths[u][t];
      total += set.states()[static_cast<std::size_t>(set.model(f.model).states.at(static_cast<std::size_t>(f.state)))]
                   .gmm.log_likelihood(x.row(static_cast<Eigen::Index>(t)).data());
      ++n;
    }
  }
  if (frames) *frames = n;
  return n ? total / static_cast<double>(n) : 0.0;
}

}  // namespace

HmmSet adapt_means(const HmmSet& set, const std::vector<const Eigen::MatrixXf*>& features,
                   const std::vector<std::vector<FrameState>>& paths, const AdaptationOptions& o,
                   AdaptationReport* report) {
  if (features.size() != paths.size()) throw Error("adaptation: features and state paths differ in number");
  for (const auto& [begin, end] : o.blocks)
    if (begin < 0 || end > set.dimension() || begin >= end) throw Error("adaptation: a feature block is out of range");
  AdaptationReport r;
  // Which class each pool state is in: the silence and short-pause models' states are silence.
  std::vector<int> state_class(set.states().size(), kSpeech);
  for (const int m : {set.silence_model(), set.short_pause_model()})
    if (m >= 0)
      for (const int s : set.model(m).states) state_class[static_cast<std::size_t>(s)] = kSilence;

  std::vector<std::map<int, GaussianStats>> stats(set.states().size());
  std::vector<double> posterior;
  long class_frames[2] = {0, 0};
  for (std::size_t u = 0; u < paths.size(); ++u) {
    const Eigen::MatrixXf& x = *features[u];
    for (std::size_t t = 0; t < paths[u].size() && static_cast<Eigen::Index>(t) < x.rows(); ++t) {
      const FrameState& f = paths[u][t];
      const int s = set.model(f.model).states.at(static_cast<std::size_t>(f.state));
      const Gmm& gmm = set.states()[static_cast<std::size_t>(s)].gmm;
      const Eigen::VectorXf o_t = x.row(static_cast<Eigen::Index>(t)).transpose();
      posterior.assign(gmm.components.size(), 0.0);
      double total = kLogZero;
      for (std::size_t m = 0; m < gmm.components.size(); ++m) {
        posterior[m] = std::log(gmm.weights[m]) + gmm.components[m].log_density(o_t.data());
        total = log_add(total, posterior[m]);
      }
      for (std::size_t m = 0; m < gmm.components.size(); ++m) {
        const double gamma = std::exp(posterior[m] - total);
        if (gamma < 1e-4) continue;
        GaussianStats& st = stats[static_cast<std::size_t>(s)][static_cast<int>(m)];
        if (st.sum.size() == 0) st.sum = Eigen::VectorXd::Zero(set.dimension());
        st.occupancy += gamma;
        st.sum += gamma * o_t.cast<double>();
      }
      ++class_frames[state_class[static_cast<std::size_t>(s)]];
    }
  }
  r.frames = class_frames[0] + class_frames[1];
  r.speech_frames = class_frames[kSpeech];
  if (r.speech_frames < o.min_frames) {
    r.reason = std::to_string(r.speech_frames) + " speech frames, fewer than the " + std::to_string(o.min_frames) +
               " adaptation needs";
    if (report) *report = r;
    return set;
  }
  const BlockTransforms all = estimate(set, stats, state_class, -1, r.frames, o);
  BlockTransforms per_class[2];
  for (int c : {kSpeech, kSilence})
    per_class[c] = class_frames[c] >= o.min_class_frames ? estimate(set, stats, state_class, c, class_frames[c], o) : all;

  HmmSet out = set;
  for (std::size_t s = 0; s < out.states().size(); ++s)
    for (Gaussian& g : out.state(static_cast<int>(s)).gmm.components) apply(g, per_class[state_class[s]], o);
  r.log_likelihood_before = path_log_likelihood(set, features, paths, nullptr);
  r.log_likelihood_after = path_log_likelihood(out, features, paths, nullptr);
  r.adapted = true;
  if (report) *report = r;
  return out;
}

}  // namespace speechface::hmm
