#include "face/cross_validation.h"

#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "core/parallel.h"
#include "face/evaluation.h"
#include "face/synthesis.h"

namespace speechface::face {

namespace {

// Pooled sums of one candidate over the folds (frames weigh every fold's mean).
struct Pool {
  double error = 0, closure = 0, frames = 0, closure_frames = 0;
};

std::vector<Method> methods_where(bool generation, bool shrinkage) {
  std::vector<Method> out;
  for (Method m : all_methods())
    if (uses_generation_means(m) == generation && uses_shrinkage(m) == shrinkage) out.push_back(m);
  return out;
}

}  // namespace

MethodSelection select_method(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                              const std::vector<Eigen::MatrixXd>& markers, const MappingOptions& mapping,
                              const SelectionOptions& options) {
  if (aligned.size() != markers.size()) throw Error("cross-validation: utterances and markers differ in number");
  const int k = std::min<int>(options.folds, static_cast<int>(aligned.size()));
  if (k < 2) throw Error("cross-validation needs at least 2 training utterances (has " + std::to_string(aligned.size()) + ")");
  const std::vector<Method> plain = methods_where(false, false), mge = methods_where(true, false),
                            shrunk = methods_where(false, true);

  // Per fold: candidate key -> (E, closure, frames). Folds are independent: run them in parallel.
  using Key = std::tuple<std::string, double, double>;
  struct Fold {
    std::vector<AlignedUtterance> train;
    std::vector<EvalUtterance> held_out;
    double frames = 0;
    MappingTables tables;
    std::map<Key, Pool> pools;
  };
  std::vector<Fold> folds(static_cast<std::size_t>(k));
  auto score = [&](Fold& f, const MappingTables& tables, const std::vector<Method>& methods, double shrinkage,
                   double ridge) {
    const auto e = evaluate_set(pca, tables, f.held_out, methods);
    const auto c = evaluate_lip_closure(pca, tables, f.held_out, methods);
    for (Method m : methods) {
      Pool& p = f.pools[{to_string(m), shrinkage, ridge}];
      p.error += e.at(to_string(m)) * f.frames;
      p.frames += f.frames;
      const auto it = c.find(to_string(m));
      if (it != c.end() && std::isfinite(it->second)) {
        p.closure += it->second * f.frames;
        p.closure_frames += f.frames;
      }
    }
  };
  std::vector<Method> shrunk_sv, shrunk_psv;
  for (Method m : shrunk) (start_level(m) == BackoffLevel::psv ? shrunk_psv : shrunk_sv).push_back(m);

  // Pass 1: the plain and MGE methods, and the SV level of the *-map methods at each tau.
  parallel_for(static_cast<std::size_t>(k), options.threads, [&](std::size_t fold) {
    Fold& f = folds[fold];
    for (std::size_t u = 0; u < aligned.size(); ++u) {
      if (u % static_cast<std::size_t>(k) == fold) {
        f.held_out.push_back({std::to_string(u), markers[u], aligned[u].phone, aligned[u].state});
        f.frames += static_cast<double>(aligned[u].phone.size());
      } else {
        f.train.push_back(aligned[u]);
      }
    }
    f.tables = train_mapping(f.train, mapping);
    score(f, f.tables, plain, 0, 0);
    for (double tau : options.shrinkages) {
      MappingTables t = f.tables;
      t.shrinkage = tau;
      score(f, t, shrunk_sv, tau, 0);
    }
    for (double ridge : options.ridges) {
      MappingTables with_mge = f.tables;
      for (BackoffLevel level : {BackoffLevel::v, BackoffLevel::sv, BackoffLevel::psv})
        train_generation_means(with_mge, level, f.train, GenerationTrainingOptions{ridge});
      score(f, with_mge, mge, 0, ridge);
    }
  });
  auto pool_all = [&] {
    std::map<Key, Pool> pooled;
    for (const Fold& fold : folds)
      for (const auto& [key, p] : fold.pools) {
        Pool& q = pooled[key];
        q.error += p.error;
        q.frames += p.frames;
        q.closure += p.closure;
        q.closure_frames += p.closure_frames;
      }
    return pooled;
  };
  // Pass 2: the PSV level, on top of its SV method's best tau, at each tau and at "no PSV
  // contexts" (psv-map = sv-map): PSV contexts are kept only as far as held-out data says.
  std::map<std::string, double> sv_tau;
  {
    std::map<std::string, double> best_error;
    for (const auto& [key, p] : pool_all()) {
      const auto& [name, tau, ridge] = key;
      if (!uses_shrinkage(parse_method(name))) continue;
      const double e = p.error / p.frames;
      if (!best_error.count(name) || e < best_error[name]) best_error[name] = e, sv_tau[name] = tau;
    }
  }
  std::vector<double> psv_taus = options.shrinkages;
  psv_taus.push_back(kNoPsvContexts);
  parallel_for(static_cast<std::size_t>(k), options.threads, [&](std::size_t fold) {
    Fold& f = folds[fold];
    for (double tau : psv_taus) {
      MappingTables t = f.tables;
      for (Method m : shrunk_psv) {
        t.method_shrinkage[to_string(shrinkage_parent(m))] = sv_tau.at(to_string(shrinkage_parent(m)));
        t.method_shrinkage[to_string(m)] = tau;
      }
      score(f, t, shrunk_psv, tau, 0);
    }
  });

  const std::map<Key, Pool> pooled = pool_all();
  MethodSelection out;
  out.folds = k;
  for (const auto& [key, p] : pooled)
    out.candidates.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), p.error / p.frames,
                              p.closure_frames > 0 ? p.closure / p.closure_frames : -1.0});
  double psv_closure = -1;
  for (const CvCandidate& c : out.candidates)
    if (c.method == "psv") psv_closure = c.closure_mm;
  const CvCandidate* best = nullptr;
  for (bool need_closure : {true, false}) {
    for (const CvCandidate& c : out.candidates) {
      if (need_closure && psv_closure >= 0 && !(c.closure_mm >= 0 && c.closure_mm <= psv_closure)) continue;
      if (!best || c.error_mm < best->error_mm) best = &c;
    }
    if (best) break;
  }
  out.method = best->method;
  out.error_mm = best->error_mm;
  out.closure_mm = best->closure_mm;
  // The model stores one shrinkage and one ridge: the selected candidate's, and for the other
  // family its own CV-best, so every method in the model is at its best setting.
  auto best_of = [&](bool generation) {
    const CvCandidate* b = nullptr;
    for (const CvCandidate& c : out.candidates) {
      const Method m = parse_method(c.method);
      if ((generation ? uses_generation_means(m) : uses_shrinkage(m)) && (!b || c.error_mm < b->error_mm)) b = &c;
    }
    return b;
  };
  const Method selected = parse_method(best->method);
  const CvCandidate* best_shrunk = uses_shrinkage(selected) ? best : best_of(false);
  const CvCandidate* best_mge = uses_generation_means(selected) ? best : best_of(true);
  out.shrinkage = best_shrunk ? best_shrunk->shrinkage : 0.0;
  out.ridge = best_mge ? best_mge->ridge : 0.0;
  // And each *-map method its own best: one tau for all let sv-map-mlpg's preference for a
  // weak prior (3 frames) decide psv-map's too, whose held-out optimum was 30 on English.
  std::map<std::string, const CvCandidate*> best_per_method;
  for (const CvCandidate& c : out.candidates) {
    if (!uses_shrinkage(parse_method(c.method))) continue;
    const CvCandidate*& b = best_per_method[c.method];
    if (!b || c.error_mm < b->error_mm) b = &c;
  }
  for (const auto& [method, c] : best_per_method) out.method_shrinkage[method] = c->shrinkage;
  return out;
}

}  // namespace speechface::face
