// Face parameters from an HMM state path (METHOD.md part 6): every 100 Hz frame looks up
// its (phone, state, context) in the mapping tables. The paper's methods v / sv / psv give
// the table means (piecewise constant per state); the *-mlpg methods (beyond the paper) run
// Tokuda et al.'s maximum-likelihood parameter generation on the same lookups, using the
// static, delta and delta-delta means and variances, which gives smooth trajectories; the
// *-mge methods run the same MLPG on means trained for minimum generation error
// (face/generation_training.h), falling back to the ML means where none were trained; the
// *-map methods look up the tables shrunk towards their parent contexts by the model's
// shrinkage (face/mapping.h shrunk_tables), with or without MLPG.
//
// This is the one registry of method names: the CLI's help, scene validation and
// evaluation all list methods from here.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "face/mapping.h"

namespace speechface::face {

enum class Method {
  v, sv, psv, v_mlpg, sv_mlpg, psv_mlpg, v_mge, sv_mge, psv_mge,
  sv_map, psv_map, sv_map_mlpg, psv_map_mlpg
};
const char* to_string(Method method);          // "v", "sv", "psv", "v-mlpg", ..., "psv-map-mlpg"
Method parse_method(const std::string& name);  // throws Error listing the names
// What a model without a cross-validated choice synthesises with: the lowest lip-closure
// error on the generated corpora (docs/results.md).
inline constexpr Method kFallbackMethod = Method::psv_mge;
std::vector<Method> all_methods();
std::vector<std::string> method_names();
// One line per method: "name: what it does" (for --help and docs).
std::string method_help();
BackoffLevel start_level(Method method);
bool uses_mlpg(Method method);
bool uses_generation_means(Method method);
bool uses_shrinkage(Method method);
// The SV method whose shrinkage a PSV *-map method's SV level uses (psv-map -> sv-map,
// psv-map-mlpg -> sv-map-mlpg); any other method is its own.
Method shrinkage_parent(Method method);

// The 100 Hz debug track: what every frame looked up and where the answer came from.
struct FrameDebug {
  std::string phone;
  int state = 0;
  int prev_viseme = 0, next_viseme = 0;
  BackoffLevel level = BackoffLevel::v;
};

struct Synthesis {
  Eigen::MatrixXd weights;  // frames x K
  std::vector<FrameDebug> track;
  std::array<int, 4> level_counts{0, 0, 0, 0};  // frames answered per BackoffLevel
};

Synthesis synthesize_detailed(const MappingTables& tables, const std::vector<std::string>& phone,
                              const std::vector<int>& state, Method method);
Eigen::MatrixXd synthesize(const MappingTables& tables, const std::vector<std::string>& phone,
                           const std::vector<int>& state, Method method);

// MLPG: the trajectory c (T x K) maximising the likelihood of [c, delta c, delta^2 c] under
// per-frame diagonal Gaussians (mean, variance: T x 3K, laid out as dynamic_features()).
// Solves (W' P W) c = W' P mu per component, a banded (pentadiagonal) SPD system.
Eigen::MatrixXd mlpg(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& variance);

}  // namespace speechface::face
