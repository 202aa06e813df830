// Lips that meet where the recorded lips meet (beyond the paper). A state's table mean
// averages every frame aligned to it, and MLPG smooths across states, so a bilabial's few
// shut frames come out as a mouth left a millimetre or two open (evaluate_lip_closure measures
// it). What closes is learned from the training corpus, not listed per language: the phones
// whose recorded lips are shut at the middle of most of their instances, and the gap they are
// shut at. At synthesis each run of such a phone whose lips stay apart gets the smallest change
// of the face parameters that brings its narrowest frame to that gap, held over the run's middle
// and faded in and out over `taper_frames` around it; the taper, or no closure at all, is chosen
// by cross-validation inside the training set (held-out E). docs/face-model.md.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "face/evaluation.h"
#include "face/generation_training.h"
#include "face/mapping.h"
#include "face/pca.h"
#include "face/synthesis.h"

namespace speechface::face {

// One cross-validated setting: taper_frames, or -1 for no closure.
struct ClosureCandidate {
  int taper_frames = -1;
  double error_mm = 0;     // held-out E, pooled over the folds
  double closure_mm = -1;  // held-out lip-closure error (evaluate_lip_closure); < 0: none measured
  bool operator==(const ClosureCandidate&) const = default;
};

struct LipClosure {
  std::vector<std::string> phones;  // the closing phones; empty: closure off
  double opening_mm = 0;               // the recorded lips' opening (LipGap) at their middles (median)
  int taper_frames = 0;
  int folds = 0;                           // of the cross-validation that chose the taper
  std::vector<ClosureCandidate> candidates;  // its table (face.json, docs)
  bool operator==(const LipClosure&) const = default;
};

// How far apart the lips are, as a function of the face parameters: the lip_upper - lip_lower
// vector is offset + per_weight * w, and its opening is that vector along `axis`, the direction
// the face parameters move it most (vertical on any face; the lips' front-back offset, which a
// closed mouth keeps, is left alone), signed to grow as PCA1, the paper's mouth opening, grows.
struct LipGap {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::MatrixXd per_weight;  // 3 x K; no columns: the basis has no lip_upper / lip_lower markers
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  explicit LipGap(const PcaFaceBasis& pca);
  bool known() const { return per_weight.cols() > 0; }
  double opening(const Eigen::VectorXd& weights) const { return axis.dot(offset + per_weight * weights); }
  // The same of a face's markers (3N).
  double opening_of(const Eigen::VectorXd& face) const {
    return axis.dot(face.segment(3 * upper, 3) - face.segment(3 * lower, 3));
  }
  Eigen::Index upper = -1, lower = -1;  // the two markers' indices
};

// The phones and their gap from the training utterances' forced alignments and recorded
// markers (frames x 3N, the alignment's rate); silence phones never close, and only instances
// between two speech phones count. A phone closes when
// at least 5 of its instances were seen and the lips were shut (their opening within
// options.shut_margin_mm of the base face's) at the middle third of at least 80 % of them.
// No taper, no folds.
LipClosure learn_lip_closure(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                             const std::vector<Eigen::MatrixXd>& markers, const std::vector<std::string>& silence_phones,
                             const LipClosureOptions& options = {});

// Closes the lips of `weights` (frames x K, one row per frame of `phone`) on every run of a
// closing phone. Nothing changes when the closure is off or the basis has no lip markers.
void close_lips(const LipClosure& closure, const LipGap& gap, const std::vector<std::string>& phone,
                Eigen::MatrixXd& weights);

struct ClosureSelection {
  int folds = 5;
  std::vector<int> tapers{0, 2, 4, 8, 16};
  int threads = 0;
};

// learn_lip_closure on all utterances, with the taper (or no closure) of the lowest held-out E:
// per fold the closing phones and opening, the tables (and, for an *-mge method, their MGE
// means with `generation`) are learned from the other folds and `method` synthesises the
// held-out utterances. Off when fewer than 2 utterances or nothing closes.
LipClosure choose_lip_closure(const PcaFaceBasis& pca, const std::vector<AlignedUtterance>& aligned,
                              const std::vector<Eigen::MatrixXd>& markers, const MappingOptions& mapping, Method method,
                              const GenerationTrainingOptions& generation, const ClosureSelection& options);

}  // namespace speechface::face
