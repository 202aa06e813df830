#include "face/generation_training.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <map>

#include "core/error.h"
#include "face/mlpg.h"

namespace speechface::face {

namespace {

// What one frame looks up: an unknown (index into the trained entries) or a fixed mean.
struct FrameLookup {
  int unknown = -1;                    // >= 0: index of the entry being trained
  const ParameterStats* stats = nullptr;
  bool closed_mouth = false;           // forced to zero weights
};

const Eigen::VectorXd& fixed_mean(const ParameterStats& s) {
  return s.generation_mean.size() ? s.generation_mean : s.mean;
}

}  // namespace

void train_generation_means(MappingTables& tables, BackoffLevel level, const std::vector<AlignedUtterance>& utterances,
                            const GenerationTrainingOptions& options) {
  if (!(options.ridge > 0)) throw Error("MGE training: the ridge must be > 0");
  if (level == BackoffLevel::fallback) throw Error("MGE training: the fallback has no table to train");
  std::map<ContextKey, ParameterStats>& table = tables.table(level);
  const Eigen::Index k = tables.components;
  const bool closed_silence = tables.silence == SilencePolicy::closed_mouth;

  // Every frame's lookup, and the entries of this level's table that frames reach.
  using Entry = std::pair<const ContextKey, ParameterStats>;
  std::map<const ParameterStats*, Entry*> entry_of;  // lookup() answers const stats
  for (Entry& entry : table) entry_of[&entry.second] = &entry;
  std::map<const ParameterStats*, int> index;
  std::vector<Entry*> entries;
  std::vector<std::vector<FrameLookup>> lookups(utterances.size());
  for (std::size_t u = 0; u < utterances.size(); ++u) {
    const AlignedUtterance& a = utterances[u];
    if (a.weights.cols() != k || static_cast<Eigen::Index>(a.phone.size()) != a.weights.rows())
      throw Error("MGE training: utterance " + std::to_string(u) + " does not match the tables");
    const std::vector<FrameContext> ctx = frame_contexts(tables.visemes, a.phone, a.state);
    for (std::size_t t = 0; t < a.phone.size(); ++t) {
      const MappingTables::Lookup found = tables.lookup(a.phone[t], a.state[t], ctx[t].prev_viseme, ctx[t].next_viseme, level);
      FrameLookup f{-1, found.stats, closed_silence && tables.is_silence(a.phone[t])};
      if (found.level == level && !f.closed_mouth) {
        const auto [it, added] = index.try_emplace(found.stats, static_cast<int>(entries.size()));
        if (added) entries.push_back(entry_of.at(found.stats));
        f.unknown = it->second;
      }
      lookups[u].push_back(f);
    }
  }
  if (entries.empty()) return;
  // The ridge pulls each mean towards its prior: the parent context's generation means
  // (PSV -> SV -> V, trained first), so that a context seen in few frames behaves like its
  // better-observed parent; V entries, and entries whose parent was not trained, towards
  // their own ML means.
  std::vector<const Eigen::VectorXd*> prior(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& [key, stats] = *entries[i];
    prior[i] = &stats.mean;
    if (level == BackoffLevel::v) continue;
    const auto& parents = tables.table(static_cast<BackoffLevel>(static_cast<int>(level) + 1));  // psv -> sv -> v
    const auto it = parents.find(parent_key(key));
    if (it != parents.end() && it->second.generation_mean.size() == 3 * k) prior[i] = &it->second.generation_mean;
  }
  for (Entry* e : entries) e->second.generation_mean = e->second.mean;

  // Per face parameter q: unknowns (entry, window) -> 3 * entry + window. For every
  // utterance, B's column for an unknown is the trajectory MLPG makes from a mean of 1 there
  // and 0 elsewhere; the normal equations (sum B'B + ridge I) m = sum B'(y - c_fixed) + ridge m_ml.
  const Eigen::Index unknowns = 3 * static_cast<Eigen::Index>(entries.size());
  for (Eigen::Index q = 0; q < k; ++q) {
    Eigen::SparseMatrix<double> normal(unknowns, unknowns);
    std::vector<Eigen::Triplet<double>> triplets;
    auto flush = [&] {
      Eigen::SparseMatrix<double> part(unknowns, unknowns);
      part.setFromTriplets(triplets.begin(), triplets.end());
      normal += part;
      triplets.clear();
    };
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
    for (std::size_t u = 0; u < utterances.size(); ++u) {
      const std::vector<FrameLookup>& frames = lookups[u];
      const Eigen::Index n = static_cast<Eigen::Index>(frames.size());
      if (n == 0) continue;
      Eigen::MatrixXd precision(n, 3);
      for (Eigen::Index t = 0; t < n; ++t)
        for (int w = 0; w < 3; ++w) precision(t, w) = 1.0 / frames[static_cast<std::size_t>(t)].stats->variance[w * k + q];
      const MlpgSystem system(precision);

      // The part of the trajectory the fixed means make, and which unknowns appear here.
      Eigen::VectorXd fixed = Eigen::VectorXd::Zero(n);
      std::map<int, Eigen::VectorXd> columns;  // unknown -> W' P e (then B's column)
      for (Eigen::Index t = 0; t < n; ++t) {
        const FrameLookup& f = frames[static_cast<std::size_t>(t)];
        for (int w = 0; w < 3; ++w) {
          if (f.unknown >= 0) {
            auto [it, added] = columns.try_emplace(3 * f.unknown + w);
            if (added) it->second = Eigen::VectorXd::Zero(n);
            system.add_mean(t, w, 1.0, it->second);
          } else if (!f.closed_mouth) {
            system.add_mean(t, w, fixed_mean(*f.stats)[w * k + q], fixed);
          }
        }
      }
      const Eigen::VectorXd residual = utterances[u].weights.col(q) - system.solve(fixed);
      std::vector<std::pair<int, Eigen::VectorXd>> b;
      b.reserve(columns.size());
      for (auto& [unknown, g] : columns) b.emplace_back(unknown, system.solve(std::move(g)));
      for (std::size_t i = 0; i < b.size(); ++i) {
        rhs[b[i].first] += b[i].second.dot(residual);
        for (std::size_t j = 0; j < b.size(); ++j)
          triplets.emplace_back(b[i].first, b[j].first, b[i].second.dot(b[j].second));
      }
      if (triplets.size() > (1u << 20)) flush();
    }
    for (Eigen::Index i = 0; i < unknowns; ++i) {
      triplets.emplace_back(i, i, options.ridge);
      rhs[i] += options.ridge * (*prior[static_cast<std::size_t>(i / 3)])[(i % 3) * k + q];
    }
    flush();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
    if (solver.info() != Eigen::Success) throw Error("MGE training: the normal equations could not be factored");
    const Eigen::VectorXd m = solver.solve(rhs);
    if (!m.allFinite()) throw Error("MGE training: the solution is not finite");
    for (Eigen::Index i = 0; i < unknowns; ++i)
      entries[static_cast<std::size_t>(i / 3)]->second.generation_mean[(i % 3) * k + q] = m[i];
  }
}

}  // namespace speechface::face
