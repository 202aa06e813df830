#include "face/synthesis.h"

#include <algorithm>

#include "core/error.h"

namespace speechface::face {

namespace {
struct MethodName {
  Method method;
  const char* name;
};
constexpr MethodName kMethods[] = {{Method::v, "v"},           {Method::sv, "sv"},
                                   {Method::psv, "psv"},       {Method::v_mlpg, "v-mlpg"},
                                   {Method::sv_mlpg, "sv-mlpg"}, {Method::psv_mlpg, "psv-mlpg"}};

BackoffLevel start_level(Method m) {
  switch (m) {
    case Method::psv:
    case Method::psv_mlpg: return BackoffLevel::psv;
    case Method::sv:
    case Method::sv_mlpg: return BackoffLevel::sv;
    default: return BackoffLevel::v;
  }
}
bool uses_mlpg(Method m) { return m == Method::v_mlpg || m == Method::sv_mlpg || m == Method::psv_mlpg; }
}  // namespace

const char* to_string(Method method) {
  for (const MethodName& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

Method parse_method(const std::string& name) {
  for (const MethodName& m : kMethods)
    if (name == m.name) return m.method;
  throw Error("unknown synthesis method '" + name + "' (expected v, sv, psv, v-mlpg, sv-mlpg or psv-mlpg)");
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
    mean.row(t) = found.stats->mean.transpose();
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
  if ((variance.array() <= 0).any() || !variance.allFinite() || !mean.allFinite())
    throw Error("MLPG: variances must be positive and finite, means finite");

  // The windows of dynamic_features(): offsets -1, 0, +1, edge frames repeated (so a window
  // reaching past an end adds its coefficient to the edge frame, as training did).
  constexpr double kWindows[3][3] = {{0, 1, 0}, {-0.5, 0, 0.5}, {1, -2, 1}};
  // W' P W is symmetric with bandwidth 2 (windows span three frames), so it is kept as its
  // three upper diagonals and factored as L D L' in O(n): a few numbers per frame, which
  // matters for a 30-minute recording (a general sparse solver needed ~40 kB per second).
  const auto size = static_cast<std::size_t>(n);
  std::vector<double> d0(size), d1(size), d2(size), rhs(size), l1(size), l2(size), diag(size), x(size);
  for (Eigen::Index q = 0; q < k; ++q) {
    std::fill(d0.begin(), d0.end(), 0.0), std::fill(d1.begin(), d1.end(), 0.0), std::fill(d2.begin(), d2.end(), 0.0);
    std::fill(rhs.begin(), rhs.end(), 0.0);
    for (Eigen::Index t = 0; t < n; ++t)
      for (int w = 0; w < 3; ++w) {
        std::size_t at[3];  // the window row, folded at the edges: frames t-1, t, t+1
        for (int o = 0; o < 3; ++o) at[o] = static_cast<std::size_t>(std::clamp<Eigen::Index>(t + o - 1, 0, n - 1));
        const double precision = 1.0 / variance(t, w * k + q);
        const double mu = mean(t, w * k + q);
        for (int a = 0; a < 3; ++a) {
          if (kWindows[w][a] == 0) continue;
          rhs[at[a]] += precision * mu * kWindows[w][a];
          for (int b = 0; b < 3; ++b) {
            if (kWindows[w][b] == 0 || at[b] < at[a]) continue;  // upper triangle only
            const double v = precision * kWindows[w][a] * kWindows[w][b];
            (at[b] == at[a] ? d0[at[a]] : at[b] == at[a] + 1 ? d1[at[a]] : d2[at[a]]) += v;
          }
        }
      }
    // (Pairs with at[b] < at[a] are the lower triangle, the mirror of what was added.)
    for (std::size_t i = 0; i < size; ++i) {
      double di = d0[i];
      if (i >= 1) di -= l1[i - 1] * l1[i - 1] * diag[i - 1];
      if (i >= 2) di -= l2[i - 2] * l2[i - 2] * diag[i - 2];
      if (!(di > 0.0)) throw Error("MLPG: the banded system is not positive definite");
      diag[i] = di;
      l1[i] = (d1[i] - (i >= 1 ? l2[i - 1] * l1[i - 1] * diag[i - 1] : 0.0)) / di;
      l2[i] = d2[i] / di;
    }
    for (std::size_t i = 0; i < size; ++i) {  // L y = rhs, then D z = y
      double y = rhs[i];
      if (i >= 1) y -= l1[i - 1] * x[i - 1];
      if (i >= 2) y -= l2[i - 2] * x[i - 2];
      x[i] = y;
    }
    for (std::size_t i = 0; i < size; ++i) x[i] /= diag[i];
    for (std::size_t i = size; i-- > 0;) {  // L' x = z
      if (i + 1 < size) x[i] -= l1[i] * x[i + 1];
      if (i + 2 < size) x[i] -= l2[i] * x[i + 2];
      out(static_cast<Eigen::Index>(i), q) = x[i];
    }
  }
  return out;
}

}  // namespace speechface::face
