#include "face/synthesis.h"

#include <algorithm>
#include <optional>

#include "core/error.h"
#include "face/mlpg.h"

namespace speechface::face {

namespace {
struct MethodName {
  Method method;
  const char* name;
  BackoffLevel level;
  bool mlpg, generation, shrinkage;
  const char* help;
};
using L = BackoffLevel;
constexpr MethodName kMethods[] = {
    {Method::v, "v", L::v, false, false, false, "HMM-V, the paper: per-state means"},
    {Method::sv, "sv", L::sv, false, false, false, "HMM-SV, the paper: + succeeding viseme"},
    {Method::psv, "psv", L::psv, false, false, false, "HMM-PSV, the paper: + both neighbours' visemes"},
    {Method::v_mlpg, "v-mlpg", L::v, true, false, false, "V means, smoothed by MLPG with their deltas"},
    {Method::sv_mlpg, "sv-mlpg", L::sv, true, false, false, "SV means through MLPG"},
    {Method::psv_mlpg, "psv-mlpg", L::psv, true, false, false, "PSV means through MLPG"},
    {Method::v_mge, "v-mge", L::v, true, true, false, "MLPG on minimum-generation-error V means"},
    {Method::sv_mge, "sv-mge", L::sv, true, true, false, "MLPG on MGE SV means"},
    {Method::psv_mge, "psv-mge", L::psv, true, true, false, "MLPG on MGE PSV means"},
    {Method::sv_map, "sv-map", L::sv, false, false, true, "SV shrunk towards V by the model's shrinkage"},
    {Method::psv_map, "psv-map", L::psv, false, false, true, "PSV shrunk towards shrunk SV"},
    {Method::sv_map_mlpg, "sv-map-mlpg", L::sv, true, false, true, "shrunk SV through MLPG"},
    {Method::psv_map_mlpg, "psv-map-mlpg", L::psv, true, false, true, "shrunk PSV through MLPG"},
};

const MethodName& entry(Method m) {
  for (const MethodName& e : kMethods)
    if (e.method == m) return e;
  throw Error("face synthesis: unknown method value");
}
}  // namespace

BackoffLevel start_level(Method m) { return entry(m).level; }
bool uses_generation_means(Method m) { return entry(m).generation; }
bool uses_mlpg(Method m) { return entry(m).mlpg; }
bool uses_shrinkage(Method m) { return entry(m).shrinkage; }
Method shrinkage_parent(Method m) {
  return m == Method::psv_map ? Method::sv_map : m == Method::psv_map_mlpg ? Method::sv_map_mlpg : m;
}

std::vector<std::string> method_names() {
  std::vector<std::string> out;
  for (const MethodName& m : kMethods) out.emplace_back(m.name);
  return out;
}

std::string method_help() {
  std::string out;
  for (const MethodName& m : kMethods) out += std::string(m.name) + ": " + m.help + "\n";
  return out;
}

const char* to_string(Method method) {
  for (const MethodName& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

Method parse_method(const std::string& name) {
  for (const MethodName& m : kMethods)
    if (name == m.name) return m.method;
  std::string names;
  for (const MethodName& m : kMethods) names += std::string(names.empty() ? "" : ", ") + m.name;
  throw Error("unknown synthesis method '" + name + "' (expected one of " + names + ")");
}

std::vector<Method> all_methods() {
  std::vector<Method> out;
  for (const MethodName& m : kMethods) out.push_back(m.method);
  return out;
}

Synthesis synthesize_detailed(const MappingTables& plain, const std::vector<std::string>& phone,
                              const std::vector<int>& state, Method method) {
  // The *-map methods read the shrunk tables (cheap to derive: one pass over the entries).
  std::optional<MappingTables> shrunk;
  if (uses_shrinkage(method)) {
    const double own = plain.shrinkage_of(to_string(method));
    shrunk = shrunk_tables(plain, plain.shrinkage_of(to_string(shrinkage_parent(method))), own);
  }
  const MappingTables& tables = shrunk ? *shrunk : plain;
  const std::vector<FrameContext> ctx = frame_contexts(tables.visemes, phone, state);  // checks lengths
  const Eigen::Index n = static_cast<Eigen::Index>(phone.size());
  const Eigen::Index k = tables.components;
  const bool closed_silence = tables.silence == SilencePolicy::closed_mouth;
  Eigen::MatrixXd mean(n, 3 * k), variance(n, 3 * k);
  Synthesis out;
  out.track.reserve(phone.size());
  for (Eigen::Index t = 0; t < n; ++t) {
    const std::size_t i = static_cast<std::size_t>(t);
    const MappingTables::Lookup found =
        tables.lookup(phone[i], state[i], ctx[i].prev_viseme, ctx[i].next_viseme, start_level(method));
    const bool generation = uses_generation_means(method) && found.stats->generation_mean.size() == 3 * k;
    mean.row(t) = (generation ? found.stats->generation_mean : found.stats->mean).transpose();
    variance.row(t) = found.stats->variance.transpose();
    // Forced silence is the closed mouth even for a silence phone never seen in training.
    if (closed_silence && tables.is_silence(phone[i])) mean.row(t).setZero();
    out.track.push_back({phone[i], state[i], ctx[i].prev_viseme, ctx[i].next_viseme, found.level});
    ++out.level_counts[static_cast<std::size_t>(found.level)];
  }
  out.weights = uses_mlpg(method) ? mlpg(mean, variance) : Eigen::MatrixXd(mean.leftCols(k));
  return out;
}

Eigen::MatrixXd synthesize(const MappingTables& tables, const std::vector<std::string>& phone,
                           const std::vector<int>& state, Method method) {
  return synthesize_detailed(tables, phone, state, method).weights;
}

Eigen::MatrixXd mlpg(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& variance) {
  if (mean.rows() != variance.rows() || mean.cols() != variance.cols() || mean.cols() % 3 != 0)
    throw Error("MLPG: means and variances must both be frames x 3K");
  const Eigen::Index n = mean.rows(), k = mean.cols() / 3;
  Eigen::MatrixXd out(n, k);
  if (n == 0) return out;
  // MlpgSystem checks the precisions and weighted_means the means.
  Eigen::MatrixXd precision(n, 3), stream_mean(n, 3);
  for (Eigen::Index q = 0; q < k; ++q) {
    for (int w = 0; w < 3; ++w) {
      precision.col(w) = variance.col(w * k + q).cwiseInverse();
      stream_mean.col(w) = mean.col(w * k + q);
    }
    const MlpgSystem system(precision);
    out.col(q) = system.solve(system.weighted_means(stream_mean));
  }
  return out;
}

}  // namespace speechface::face
