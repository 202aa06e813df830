// HMM state -> face parameters (METHOD.md part 6): the HMM-V, HMM-SV and HMM-PSV tables,
// learned from state-aligned training frames, and the backoff used to look them up.
// Plain data in, plain data out: the alignment comes from whoever ran the HMMs.
#pragma once
#include <Eigen/Core>
#include <compare>
#include <map>
#include <string>
#include <vector>

#include "core/phones.h"
#include "face/viseme.h"

namespace speechface::face {

// One training utterance at the HMM frame rate (100 Hz): per frame its phone and HMM state
// (0-based, 0..2 for the paper's models) and its projected face parameters (frames x K).
struct AlignedUtterance {
  std::vector<std::string> phone;
  std::vector<int> state;
  Eigen::MatrixXd weights;
};

// A phone instance: a run of frames. A new one starts where the phone name changes or the
// state goes back (a left-to-right model never returns to an earlier state).
struct Segment {
  std::string phone;
  int begin = 0, end = 0;  // frames [begin, end)
  int first_state = 0, last_state = 0;
};
std::vector<Segment> segment_frames(const std::vector<std::string>& phone, const std::vector<int>& state);

// Silence frames either look up their own trained means like any phone (own_means, the
// paper: silB/silE are HMMs whose frames are averaged like the others), or are forced to the
// closed mouth, zero weights (closed_mouth).
enum class SilencePolicy { own_means, closed_mouth };
const char* to_string(SilencePolicy policy);
SilencePolicy parse_silence_policy(const std::string& name);  // "own-means" | "closed-mouth"

struct MappingOptions {
  std::vector<std::string> silence_phones = default_silence_phones();
  SilencePolicy silence = SilencePolicy::own_means;
  VisemeRule viseme_rule = VisemeRule::tertiles;
  int min_count = 1;             // a context with fewer training frames counts as unseen
  double variance_floor = 0.01;  // x the global variance of each stream dimension
};

// Which table answered a lookup; deeper levels are the backoff.
enum class BackoffLevel { psv = 0, sv = 1, v = 2, fallback = 3 };
const char* to_string(BackoffLevel level);

// (phone, state[, preceding viseme][, succeeding viseme]); -1 = not part of this table's key.
struct ContextKey {
  std::string phone;
  int state = 0;
  int prev_viseme = -1;
  int next_viseme = -1;
  auto operator<=>(const ContextKey&) const = default;
};
// The next coarser context of the backoff: a PSV key without its preceding viseme is the
// SV key, an SV key without its succeeding viseme the V key.
ContextKey parent_key(ContextKey key);

// Statistics of the 3K-dimensional observation [static | delta | delta-delta] of the face
// parameters (see dynamic_features) over the frames of one context.
struct ParameterStats {
  int count = 0;
  Eigen::VectorXd mean;      // 3K
  Eigen::VectorXd variance;  // 3K, diagonal, floored
  // 3K means trained for minimum generation error (face/generation_training.h), used by
  // the *-mge methods; empty when not trained.
  Eigen::VectorXd generation_mean;
  bool operator==(const ParameterStats&) const = default;
};

struct MappingTables {
  int components = 0;  // K
  VisemeClasses visemes;
  std::vector<std::string> silence_phones;
  SilencePolicy silence = SilencePolicy::own_means;
  int min_count = 1;
  // Hierarchical shrinkage (MAP) of the *-map methods, in frames: an SV entry seen in n
  // frames becomes (n mean + tau parent) / (n + tau) of its V parent, a PSV entry the same of
  // its shrunk SV parent (second moments likewise). 0: the *-map methods equal the plain ones.
  double shrinkage = 0;
  // Each *-map method's own shrinkage, chosen by cross-validation (face/cross_validation.h):
  // SV and PSV contexts do not overfit alike. sv-map's value shrinks SV towards V; psv-map's
  // shrinks PSV towards that shrunk SV (its SV level is sv-map's), and likewise for the
  // -mlpg pair. A method without an entry uses `shrinkage` at every level.
  std::map<std::string, double> method_shrinkage;
  double shrinkage_of(const std::string& method) const {
    const auto it = method_shrinkage.find(method);
    return it != method_shrinkage.end() ? it->second : shrinkage;
  }
  std::map<ContextKey, ParameterStats> v, sv, psv;  // every context seen, with its count
  ParameterStats fallback;  // unknown phones: the closed mouth (zero), pooled variances

  struct Lookup {
    const ParameterStats* stats;
    BackoffLevel level;
  };
  // Starts at `start` (psv, sv or v) and backs off PSV -> SV -> V -> fallback past any
  // context with fewer than min_count training frames.
  Lookup lookup(const std::string& phone, int state, int prev_viseme, int next_viseme, BackoffLevel start) const;
  bool is_silence(const std::string& phone) const;
  // The table of a level (psv, sv or v); throws Error for the fallback, which has none.
  std::map<ContextKey, ParameterStats>& table(BackoffLevel level);
  const std::map<ContextKey, ParameterStats>& table(BackoffLevel level) const;
};

// The tables with every SV / PSV entry's mean and variance shrunk towards its parent by
// `tau` frames (see MappingTables::shrinkage); V, the fallback and the MGE means are left as
// they are. Entries seen 1000 times stay near their own means; once, near their parent's.
// SV entries lean on V by `tau_sv` frames, PSV entries on the shrunk SV by `tau_psv`: each
// level its own prior strength, as HTS grows each level of its context tree only as far as
// held-out data supports it. tau_psv = kNoPsvContexts makes every PSV entry its SV parent.
MappingTables shrunk_tables(const MappingTables& tables, double tau_sv, double tau_psv);
inline MappingTables shrunk_tables(const MappingTables& tables, double tau) { return shrunk_tables(tables, tau, tau); }
inline MappingTables shrunk_tables(const MappingTables& tables) { return shrunk_tables(tables, tables.shrinkage); }
inline constexpr double kNoPsvContexts = 1e9;  // frames: a prior no context's data outweighs

// Per frame: the viseme of the preceding phone instance's last state and of the succeeding
// one's first state (the paper's 3rd and 1st states); at an utterance edge the closed mouth's.
struct FrameContext {
  int prev_viseme = 0;
  int next_viseme = 0;
};
std::vector<FrameContext> frame_contexts(const VisemeClasses& visemes, const std::vector<std::string>& phone,
                                         const std::vector<int>& state);

// frames x K -> frames x 3K: statics, deltas 0.5 (c[t+1] - c[t-1]) and delta-deltas
// c[t+1] - 2 c[t] + c[t-1], with the edge frames repeated beyond both ends.
Eigen::MatrixXd dynamic_features(const Eigen::MatrixXd& weights);

// Throws Error naming the utterance (by index) when its lengths disagree.
MappingTables train_mapping(const std::vector<AlignedUtterance>& utterances, const MappingOptions& options);

}  // namespace speechface::face
