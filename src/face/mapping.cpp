#include "face/mapping.h"

#include <algorithm>
#include <utility>

#include "core/error.h"

namespace speechface::face {

const char* to_string(SilencePolicy policy) {
  return policy == SilencePolicy::closed_mouth ? "closed-mouth" : "own-means";
}

SilencePolicy parse_silence_policy(const std::string& name) {
  if (name == "own-means") return SilencePolicy::own_means;
  if (name == "closed-mouth") return SilencePolicy::closed_mouth;
  throw Error("unknown silence policy '" + name + "' (expected own-means or closed-mouth)");
}

const char* to_string(BackoffLevel level) {
  switch (level) {
    case BackoffLevel::psv: return "psv";
    case BackoffLevel::sv: return "sv";
    case BackoffLevel::v: return "v";
    case BackoffLevel::fallback: return "fallback";
  }
  return "?";
}

std::vector<Segment> segment_frames(const std::vector<std::string>& phone, const std::vector<int>& state) {
  if (phone.size() != state.size())
    throw Error("state path has " + std::to_string(phone.size()) + " phone labels but " +
                std::to_string(state.size()) + " states");
  std::vector<Segment> segments;
  for (std::size_t t = 0; t < phone.size(); ++t) {
    const int frame = static_cast<int>(t);
    if (state[t] < 0) throw Error("frame " + std::to_string(t) + ": negative HMM state " + std::to_string(state[t]));
    if (segments.empty() || phone[t] != segments.back().phone || state[t] < state[t - 1]) {
      segments.push_back({phone[t], frame, frame + 1, state[t], state[t]});
    } else {
      segments.back().end = frame + 1;
      segments.back().last_state = state[t];
    }
  }
  return segments;
}

std::vector<FrameContext> frame_contexts(const VisemeClasses& visemes, const std::vector<std::string>& phone,
                                         const std::vector<int>& state) {
  const std::vector<Segment> segments = segment_frames(phone, state);
  const int edge = visemes.classify(0.0);  // outside the utterance: the closed mouth
  std::vector<FrameContext> contexts(phone.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    FrameContext c{edge, edge};
    if (i > 0) c.prev_viseme = visemes.of(segments[i - 1].phone, segments[i - 1].last_state);
    if (i + 1 < segments.size()) c.next_viseme = visemes.of(segments[i + 1].phone, segments[i + 1].first_state);
    for (int t = segments[i].begin; t < segments[i].end; ++t) contexts[t] = c;
  }
  return contexts;
}

Eigen::MatrixXd dynamic_features(const Eigen::MatrixXd& weights) {
  const Eigen::Index n = weights.rows(), k = weights.cols();
  Eigen::MatrixXd out(n, 3 * k);
  for (Eigen::Index t = 0; t < n; ++t) {
    const auto prev = weights.row(std::max<Eigen::Index>(t - 1, 0));
    const auto next = weights.row(std::min<Eigen::Index>(t + 1, n - 1));
    out.block(t, 0, 1, k) = weights.row(t);
    out.block(t, k, 1, k) = 0.5 * (next - prev);
    out.block(t, 2 * k, 1, k) = next - 2.0 * weights.row(t) + prev;
  }
  return out;
}

ContextKey parent_key(ContextKey key) {
  (key.prev_viseme >= 0 ? key.prev_viseme : key.next_viseme) = -1;
  return key;
}

const std::map<ContextKey, ParameterStats>& MappingTables::table(BackoffLevel level) const {
  switch (level) {
    case BackoffLevel::psv: return psv;
    case BackoffLevel::sv: return sv;
    case BackoffLevel::v: return v;
    case BackoffLevel::fallback: break;
  }
  throw Error("face mapping: the fallback has no context table");
}

std::map<ContextKey, ParameterStats>& MappingTables::table(BackoffLevel level) {
  return const_cast<std::map<ContextKey, ParameterStats>&>(std::as_const(*this).table(level));
}

bool MappingTables::is_silence(const std::string& phone) const {
  return std::find(silence_phones.begin(), silence_phones.end(), phone) != silence_phones.end();
}

MappingTables::Lookup MappingTables::lookup(const std::string& phone, int state, int prev_viseme, int next_viseme,
                                            BackoffLevel start) const {
  auto usable = [&](const std::map<ContextKey, ParameterStats>& table, const ContextKey& key) -> const ParameterStats* {
    const auto it = table.find(key);
    return it != table.end() && it->second.count >= min_count ? &it->second : nullptr;
  };
  ContextKey key{phone, state, prev_viseme, next_viseme};
  for (BackoffLevel level : {BackoffLevel::psv, BackoffLevel::sv, BackoffLevel::v}) {
    if (start <= level)
      if (const ParameterStats* s = usable(table(level), key)) return {s, level};
    key = parent_key(key);
  }
  return {&fallback, BackoffLevel::fallback};
}

MappingTables shrunk_tables(const MappingTables& tables, double tau_sv, double tau_psv) {
  MappingTables out = tables;
  // Shrinks `child` towards `parent`: the posterior mean under a prior worth tau frames, and
  // the matching second moment, so a rare context's variance also leans on its parent's.
  auto shrink = [](ParameterStats& child, const ParameterStats& parent, double tau) {
    if (!(tau > 0)) return;
    const double n = child.count;
    const Eigen::ArrayXd m = (n * child.mean.array() + tau * parent.mean.array()) / (n + tau);
    const Eigen::ArrayXd second = (n * (child.variance.array() + child.mean.array().square()) +
                                   tau * (parent.variance.array() + parent.mean.array().square())) / (n + tau);
    child.variance = (second - m.square()).cwiseMax(child.variance.array().min(parent.variance.array())).matrix();
    child.mean = m.matrix();
  };
  for (auto& [key, stats] : out.sv) {
    const auto parent = out.v.find(parent_key(key));
    if (parent != out.v.end()) shrink(stats, parent->second, tau_sv);
  }
  for (auto& [key, stats] : out.psv) {
    const auto parent = out.sv.find(parent_key(key));  // already shrunk
    if (parent != out.sv.end()) shrink(stats, parent->second, tau_psv);
  }
  return out;
}

namespace {

struct Accumulator {
  long count = 0;
  Eigen::VectorXd sum, sum_sq;
  void add(const Eigen::VectorXd& x) {
    if (count == 0) {
      sum = Eigen::VectorXd::Zero(x.size());
      sum_sq = Eigen::VectorXd::Zero(x.size());
    }
    ++count;
    sum += x;
    sum_sq += x.cwiseProduct(x);
  }
  Eigen::VectorXd mean() const { return sum / static_cast<double>(count); }
  Eigen::VectorXd variance() const {
    const Eigen::VectorXd m = mean();
    return (sum_sq / static_cast<double>(count) - m.cwiseProduct(m)).cwiseMax(0.0);
  }
};

void validate(const std::vector<AlignedUtterance>& utterances) {
  if (utterances.empty()) throw Error("face mapping: no training utterances");
  const Eigen::Index k = utterances.front().weights.cols();
  if (k < 1) throw Error("face mapping: utterance 0 has no face parameters");
  for (std::size_t u = 0; u < utterances.size(); ++u) {
    const AlignedUtterance& a = utterances[u];
    const std::string where = "face mapping: training utterance " + std::to_string(u) + ": ";
    if (a.phone.size() != a.state.size() || static_cast<Eigen::Index>(a.phone.size()) != a.weights.rows())
      throw Error(where + std::to_string(a.phone.size()) + " phone labels, " + std::to_string(a.state.size()) +
                  " states and " + std::to_string(a.weights.rows()) + " face-parameter frames (expected equal)");
    if (a.weights.cols() != k)
      throw Error(where + std::to_string(a.weights.cols()) + " face parameters per frame, utterance 0 has " +
                  std::to_string(k));
    if (!a.weights.allFinite()) throw Error(where + "a face parameter is not a finite number");
  }
}

}  // namespace

MappingTables train_mapping(const std::vector<AlignedUtterance>& utterances, const MappingOptions& options) {
  validate(utterances);
  if (options.min_count < 1) throw Error("face mapping: min_count must be >= 1");
  MappingTables tables;
  tables.components = static_cast<int>(utterances.front().weights.cols());
  tables.silence_phones = options.silence_phones;
  tables.silence = options.silence;
  tables.min_count = options.min_count;
  const bool closed_silence = options.silence == SilencePolicy::closed_mouth;

  // Pass 1: the mean PCA1 of every (phone, state) gives the visemes.
  std::map<PhoneState, std::pair<double, long>> pca1;
  for (const AlignedUtterance& a : utterances)
    for (std::size_t t = 0; t < a.phone.size(); ++t) {
      auto& [sum, n] = pca1[{a.phone[t], a.state[t]}];
      sum += a.weights(static_cast<Eigen::Index>(t), 0);
      ++n;
    }
  std::map<PhoneState, double> pca1_mean;
  for (const auto& [key, acc] : pca1)
    pca1_mean[key] = closed_silence && tables.is_silence(key.first) ? 0.0 : acc.first / static_cast<double>(acc.second);
  tables.visemes = assign_visemes(pca1_mean, options.silence_phones, options.viseme_rule);

  // Pass 2: statistics of [static | delta | delta-delta] per context at every level.
  std::map<ContextKey, Accumulator> v, sv, psv;
  Accumulator global;
  for (const AlignedUtterance& a : utterances) {
    const Eigen::MatrixXd obs = dynamic_features(a.weights);
    const std::vector<FrameContext> ctx = frame_contexts(tables.visemes, a.phone, a.state);
    for (std::size_t t = 0; t < a.phone.size(); ++t) {
      const Eigen::VectorXd x = obs.row(static_cast<Eigen::Index>(t)).transpose();
      v[{a.phone[t], a.state[t], -1, -1}].add(x);
      sv[{a.phone[t], a.state[t], -1, ctx[t].next_viseme}].add(x);
      psv[{a.phone[t], a.state[t], ctx[t].prev_viseme, ctx[t].next_viseme}].add(x);
      global.add(x);
    }
  }

  // Floors relative to the pooled variance keep a context seen a few times from claiming
  // near-zero variance (which would let MLPG pin it exactly).
  const Eigen::VectorXd floor = (options.variance_floor * global.variance()).cwiseMax(1e-12);
  const Eigen::Index k = tables.components;
  auto finish = [&](const Accumulator& acc, bool zero_mean) {
    ParameterStats s;
    s.count = static_cast<int>(acc.count);
    s.mean = zero_mean ? Eigen::VectorXd::Zero(3 * k) : acc.mean();
    s.variance = acc.variance().cwiseMax(floor);
    return s;
  };
  for (const auto& [level, accumulated] :
       {std::pair{BackoffLevel::v, &v}, std::pair{BackoffLevel::sv, &sv}, std::pair{BackoffLevel::psv, &psv}})
    for (const auto& [key, acc] : *accumulated)
      tables.table(level)[key] = finish(acc, closed_silence && tables.is_silence(key.phone));
  tables.fallback = finish(global, true);
  return tables;
}

}  // namespace speechface::face
