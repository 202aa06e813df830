#include "face/synthesis.h"

#include <algorithm>

#include "core/error.h"
#include "face/mlpg.h"

namespace speechface::face {

namespace {
struct MethodName {
  Method method;
  const char* name;
};
constexpr MethodName kMethods[] = {{Method::v, "v"},           {Method::sv, "sv"},           {Method::psv, "psv"},
                                   {Method::v_mlpg, "v-mlpg"}, {Method::sv_mlpg, "sv-mlpg"}, {Method::psv_mlpg, "psv-mlpg"},
                                   {Method::v_mge, "v-mge"},   {Method::sv_mge, "sv-mge"},   {Method::psv_mge, "psv-mge"}};

BackoffLevel start_level(Method m) {
  switch (m) {
    case Method::psv:
    case Method::psv_mlpg:
    case Method::psv_mge: return BackoffLevel::psv;
    case Method::sv:
    case Method::sv_mlpg:
    case Method::sv_mge: return BackoffLevel::sv;
    default: return BackoffLevel::v;
  }
}
bool uses_generation_means(Method m) { return m == Method::v_mge || m == Method::sv_mge || m == Method::psv_mge; }
bool uses_mlpg(Method m) {
  return m == Method::v_mlpg || m == Method::sv_mlpg || m == Method::psv_mlpg || uses_generation_means(m);
}
}  // namespace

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

Synthesis synthesize_detailed(const MappingTables& tables, const std::vector<std::string>& phone,
                              const std::vector<int>& state, Method method) {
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
