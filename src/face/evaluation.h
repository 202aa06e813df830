// The paper's error measure (METHOD.md part 7) and its Table 1: E = the mean, over every
// marker of every frame, of the 3-D Euclidean distance (mm) between the recorded marker and
// the one reconstructed from synthesized face parameters. Means are pooled over all
// marker-frames of a set (long utterances weigh more), as the paper's per-frame average does.
#pragma once
#include <Eigen/Core>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "face/cross_validation.h"
#include "face/pca.h"
#include "face/synthesis.h"

namespace speechface::face {

struct ErrorSum {
  double sum_mm = 0;
  long count = 0;  // marker-frames
  double mean() const;  // NaN when empty
  void add(const ErrorSum& other);
};

// recorded: frames x 3N markers; weights: frames x K. Compares the common length; lengths
// may differ by at most max_length_mismatch frames (rounding of rates), else throws Error.
ErrorSum marker_error(const PcaFaceBasis& model, const Eigen::MatrixXd& recorded, const Eigen::MatrixXd& weights,
                      int max_length_mismatch = 2);

// One utterance to evaluate: its recorded markers (100 Hz) and a state path for them, either
// decoded from the audio (content unknown, the paper's test) or forced-aligned.
struct EvalUtterance {
  std::string name;
  Eigen::MatrixXd markers;
  std::vector<std::string> phone;
  std::vector<int> state;
};

struct LipClosure;  // face/lip_closure.h

// Method name -> E (mm) pooled over the set; with `closure`, each method's face with the
// lips closed by it (face/lip_closure.h), as the model synthesises.
std::map<std::string, double> evaluate_set(const PcaFaceBasis& model, const MappingTables& tables,
                                           const std::vector<EvalUtterance>& set, const std::vector<Method>& methods,
                                           const LipClosure* closure = nullptr);

// Beyond the paper's E: lip closure, which E averages away (a bilabial lasts a few frames).
// At the speech frames (not silence in the state path) where the recording's lips are shut
// (the lip_upper-lip_lower distance at most `shut_margin_mm` above the base face's), the
// mean |synthesized gap - recorded gap| in mm. Method name -> mm; empty when the model has
// no markers named lip_upper and lip_lower.
struct LipClosureOptions {
  double shut_margin_mm = 1.0;
};
std::map<std::string, double> evaluate_lip_closure(const PcaFaceBasis& model, const MappingTables& tables,
                                                   const std::vector<EvalUtterance>& set,
                                                   const std::vector<Method>& methods, const LipClosureOptions& options = {},
                                                   const LipClosure* closure = nullptr);
// The same for one utterance's synthesized weights (frames x K): the sum and count of its
// shut frames' gap errors (count 0 without lip markers or shut frames).
ErrorSum lip_closure_error(const PcaFaceBasis& model, const MappingTables& tables, const EvalUtterance& utterance,
                           const Eigen::MatrixXd& weights, const LipClosureOptions& options = {});
// What the model synthesises for an utterance: `method` on the tables, then `closure` if given.
Eigen::MatrixXd synthesize_face(const PcaFaceBasis& model, const MappingTables& tables, const EvalUtterance& utterance,
                                Method method, const LipClosure* closure);

// Table 1: closed (training list) and open (test list) sets x methods, from the decoded state
// path; the *_forced maps hold E with the forced alignment (mapping error alone).
struct TableResult {
  std::map<std::string, double> closed, open, closed_forced, open_forced;
  std::map<std::string, double> closure_closed, closure_open;  // evaluate_lip_closure, decoded path
  int components = 0;
  std::vector<double> contribution;
  double phone_accuracy = -1;  // percent; < 0: not measured
  std::string default_method;  // what animate uses with this model (empty: not reported)
  MethodSelection selection;   // the model's cross-validated choice, if it has one
  nlohmann::json to_json() const;
  std::string to_markdown() const;
};

}  // namespace speechface::face
