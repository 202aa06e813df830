// Choosing the synthesis method and its smoothing by K-fold cross-validation inside the
// training set (never the test set): the training utterances are split into K folds; for
// each, visemes and tables are trained on the other K-1 (the PCA basis is shared) and every
// candidate (method x shrinkage x MGE ridge) synthesises the held-out fold from its forced
// alignment. The candidate with the
// lowest held-out E whose lip-closure error is no worse than plain PSV's wins (E alone if
// none qualifies). docs/face-model.md says why these candidates.
#pragma once
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "face/generation_training.h"
#include "face/mapping.h"
#include "face/pca.h"

namespace speechface::face {

struct CvCandidate {
  std::string method;
  double shrinkage = 0;  // frames; for the *-map methods
  double ridge = 0;      // frames; for the *-mge methods
  double error_mm = 0;   // held-out E, pooled over the folds
  double closure_mm = -1;  // held-out lip-closure error; < 0: not measured (no lip markers)
  bool operator==(const CvCandidate&) const = default;
};

struct MethodSelection {
  std::string method;  // the selected one; empty: no selection recorded (older models)
  double shrinkage = 0, ridge = 0;
  std::map<std::string, double> method_shrinkage;  // every *-map method at its CV-best shrinkage
  int folds = 0;
  double error_mm = 0, closure_mm = -1;  // the selected candidate's CV estimate
  std::vector<CvCandidate> candidates;
  bool operator==(const MethodSelection&) const = default;
};

struct SelectionOptions {
  int folds = 5;
  std::vector<double> shrinkages{3, 10, 30, 100, 300, 1000};
  std::vector<double> ridges{3, 10, 30, 100};
  int threads = 0;
};

// One training utterance as cross-validation needs it: the alignment and projected weights
// (`aligned`) and the recorded markers at the same frames (for E).
MethodSelection select_method(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                              const std::vector<Eigen::MatrixXd>& markers, const MappingOptions& mapping,
                              const SelectionOptions& options);

}  // namespace speechface::face
