#include "hmm/sequence_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "hmm/labels.h"

namespace speechface::hmm {
namespace {

// Probability of passing element `e` without emitting, and the cells it uses.
struct Skip {
  double prob = 0.0;
  std::vector<TransitionRef> refs;
};

// An optional element is entered or skipped with equal probability (HTK's network
// builder does the same for an optional word): no parameter of the model is used.
constexpr double kOptionalBranch = 0.5;

Skip skip_of(const HmmSet& set, const SequenceElement& e) {
  const HmmModel& m = set.model(e.model);
  const Eigen::MatrixXd& a = set.transitions()[m.transition].probs;
  const int exit = m.emitting_count() + 1;
  if (e.optional) return {kOptionalBranch, {}};
  if (a(0, exit) > 0.0) return {a(0, exit), {{m.transition, 0, exit}}};
  return {};
}

double enter_factor(const SequenceElement& e) { return e.optional ? kOptionalBranch : 1.0; }

// Fewest frames a path through the model needs (0 for a tee model).
int min_frames_of(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  std::vector<int> dist(n, std::numeric_limits<int>::max());
  dist[0] = 0;
  for (int pass = 0; pass < n; ++pass)
    for (int i = 0; i < n - 1; ++i)
      if (dist[i] != std::numeric_limits<int>::max())
        for (int j = 1; j < n; ++j)
          if (a(i, j) > 0.0 && j != i) dist[j] = std::min(dist[j], dist[i] + (j == n - 1 ? 0 : 1));
  return dist[n - 1];
}

}  // namespace

SequenceGraph build_sequence_graph(const HmmSet& set, const std::vector<SequenceElement>& sequence) {
  if (sequence.empty()) throw Error("the phone sequence is empty");
  SequenceGraph g;
  std::vector<int> first_node;
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const HmmModel& m = set.model(sequence[k].model);
    first_node.push_back(static_cast<int>(g.nodes.size()));
    for (int s = 0; s < m.emitting_count(); ++s)
      g.nodes.push_back({static_cast<int>(k), sequence[k].model, s, m.states[s]});
    if (!sequence[k].optional) {
      const int need = min_frames_of(set.transitions()[m.transition].probs);
      if (need == std::numeric_limits<int>::max())
        throw Error("model \"" + m.name + "\" has no path from entry to exit");
      g.min_frames += need;
    }
  }
  const int elements = static_cast<int>(sequence.size());
  auto matrix = [&](int k) -> const Eigen::MatrixXd& {
    return set.transitions()[set.model(sequence[k].model).transition].probs;
  };
  auto add = [&](int from, int to, double p, std::vector<TransitionRef> refs) {
    if (p > 0.0 && (from >= 0 || to >= 0)) g.arcs.push_back({from, to, std::log(p), std::move(refs)});
  };
  // Arcs that leave through element k's exit (or start before element 0, k = -1)
  // and enter element k2 > k, skipping everything in between.
  auto connect = [&](int from_node, int k, double p0, const std::vector<TransitionRef>& refs0) {
    double p = p0;
    std::vector<TransitionRef> refs = refs0;
    for (int k2 = k + 1; k2 <= elements; ++k2) {
      if (k2 == elements) {
        add(from_node, -1, p, refs);
        break;
      }
      const HmmModel& m2 = set.model(sequence[k2].model);
      const Eigen::MatrixXd& a2 = matrix(k2);
      for (int j = 0; j < m2.emitting_count(); ++j) {
        if (a2(0, j + 1) <= 0.0) continue;
        std::vector<TransitionRef> r = refs;
        r.push_back({m2.transition, 0, j + 1});
        add(from_node, first_node[k2] + j, p * enter_factor(sequence[k2]) * a2(0, j + 1), std::move(r));
      }
      const Skip skip = skip_of(set, sequence[k2]);
      if (skip.prob <= 0.0) break;
      p *= skip.prob;
      refs.insert(refs.end(), skip.refs.begin(), skip.refs.end());
    }
  };
  connect(-1, -1, 1.0, {});
  for (int k = 0; k < elements; ++k) {
    const HmmModel& m = set.model(sequence[k].model);
    const Eigen::MatrixXd& a = matrix(k);
    const int n = m.emitting_count();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j)
        add(first_node[k] + i, first_node[k] + j, a(i + 1, j + 1), {{m.transition, i + 1, j + 1}});
      if (a(i + 1, n + 1) > 0.0) connect(first_node[k] + i, k, a(i + 1, n + 1), {{m.transition, i + 1, n + 1}});
    }
  }
  std::stable_sort(g.arcs.begin(), g.arcs.end(), [](const auto& x, const auto& y) {
    const int tx = x.to < 0 ? std::numeric_limits<int>::max() : x.to;
    const int ty = y.to < 0 ? std::numeric_limits<int>::max() : y.to;
    return tx < ty;
  });
  return g;
}

int phone_model(const HmmSet& set, const std::string& phone) {
  const int m = set.find(phone);
  return m >= 0 ? m : set.find(fold_stress(phone));
}

std::vector<SequenceElement> sequence_elements(const HmmSet& set, const std::vector<std::string>& phones,
                                               const std::string& what) {
  if (phones.empty()) throw Error(what + ": the phone sequence is empty");
  std::vector<SequenceElement> out;
  const int sil = set.silence_model();
  for (std::size_t i = 0; i < phones.size(); ++i) {
    const int m = phone_model(set, phones[i]);
    if (m < 0)
      throw Error(what + ": phone \"" + phones[i] + "\" (number " + std::to_string(i + 1) +
                  " in the sequence) has no model in the HMM set");
    out.push_back({m, false});
  }
  if (sil >= 0) {
    if (out.front().model != sil) out.insert(out.begin(), {sil, true});
    if (out.back().model != sil) out.push_back({sil, true});
  }
  return out;
}

}  // namespace speechface::hmm

namespace speechface::hmm {

void require_frames(const SequenceGraph& g, long frames, const std::string& what) {
  if (frames < g.min_frames)
    throw Error(what + ": the phone sequence needs at least " + std::to_string(g.min_frames) +
                " frames (" + std::to_string(g.min_frames * 10) + " ms) but the audio has only " +
                std::to_string(frames) + " (labels longer than the audio?)");
}

Eigen::MatrixXd node_log_likelihoods(const SequenceGraph& g, const GmmScorer& scorer, const Eigen::MatrixXf& features) {
  // Row-major copy so every frame is one contiguous vector.
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x = features;
  const auto n = static_cast<Eigen::Index>(g.nodes.size());
  Eigen::MatrixXd out(x.rows(), n);
  std::vector<int> first_with_pdf(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    first_with_pdf[j] = static_cast<int>(j);
    for (Eigen::Index k = 0; k < j; ++k)
      if (g.nodes[k].pdf == g.nodes[j].pdf) {
        first_with_pdf[j] = static_cast<int>(k);
        break;
      }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (first_with_pdf[j] != j) {
      out.col(j) = out.col(first_with_pdf[j]);
      continue;
    }
    for (Eigen::Index t = 0; t < x.rows(); ++t) out(t, j) = scorer.log_likelihood(g.nodes[j].pdf, x.row(t).data());
  }
  return out;
}

std::vector<int> viterbi_path(const SequenceGraph& g, const Eigen::MatrixXd& ll, const std::string& what,
                              double* log_likelihood) {
  const Eigen::Index frames = ll.rows();
  const auto n = static_cast<Eigen::Index>(g.nodes.size());
  require_frames(g, frames, what);
  Eigen::MatrixXd delta = Eigen::MatrixXd::Constant(frames, n, kLogZero);
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> back = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic>::Constant(frames, n, -1);
  for (const auto& arc : g.arcs)
    if (arc.from < 0 && arc.to >= 0 && arc.log_prob + ll(0, arc.to) > delta(0, arc.to)) {
      delta(0, arc.to) = arc.log_prob + ll(0, arc.to);
    }
  for (Eigen::Index t = 1; t < frames; ++t) {
    for (std::size_t a = 0; a < g.arcs.size(); ++a) {
      const auto& arc = g.arcs[a];
      if (arc.from < 0 || arc.to < 0) continue;
      const double v = delta(t - 1, arc.from) + arc.log_prob;
      if (v > delta(t, arc.to)) {
        delta(t, arc.to) = v;
        back(t, arc.to) = arc.from;
      }
    }
    for (Eigen::Index j = 0; j < n; ++j)
      if (delta(t, j) != kLogZero) delta(t, j) += ll(t, j);
  }
  double best = kLogZero;
  int node = -1;
  for (const auto& arc : g.arcs)
    if (arc.to < 0 && arc.from >= 0 && delta(frames - 1, arc.from) + arc.log_prob > best) {
      best = delta(frames - 1, arc.from) + arc.log_prob;
      node = arc.from;
    }
  if (node < 0) throw Error(what + ": no state path fits the audio (too few frames for the phone sequence)");
  if (log_likelihood) *log_likelihood = best;
  std::vector<int> path(static_cast<std::size_t>(frames));
  for (Eigen::Index t = frames - 1; t >= 0; --t) {
    path[static_cast<std::size_t>(t)] = node;
    if (t > 0) node = back(t, node);
  }
  return path;
}

}  // namespace speechface::hmm
