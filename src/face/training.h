// Training the face part of a model from plain data: per utterance a state alignment (from
// the HMMs' forced alignment) and the head-stabilised markers at the same 100 Hz rate.
// Steps: closed-mouth base face -> PCA -> projection -> visemes -> V / SV / PSV tables
// -> their minimum-generation-error means.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "face/cross_validation.h"
#include "face/generation_training.h"
#include "face/mapping.h"
#include "face/model_file.h"
#include "face/pca.h"

namespace speechface::face {

struct AlignedFaceUtterance {
  std::string name;                 // for error messages
  std::vector<std::string> phone;   // per 100 Hz frame
  std::vector<int> state;           // per frame, 0-based HMM state
  Eigen::MatrixXd markers;          // frames x 3N at 100 Hz (see face/resample.h), mm
};

struct FaceTrainOptions {
  PcaOptions pca;
  MappingOptions mapping;
  // Minimum-generation-error means for the *-mge methods (V, then SV, then PSV); none if unset.
  std::optional<GenerationTrainingOptions> generation = GenerationTrainingOptions{};
  // K-fold cross-validation over the training utterances picks the method, the shrinkage
  // and the MGE ridge (face/cross_validation.h); none if unset (the options above are kept).
  std::optional<SelectionOptions> selection;
  // Lips closed on the phones that close them, the taper chosen by cross-validation inside the
  // training set (face/lip_closure.h); none if unset.
  std::optional<ClosureSelection> closure;
  std::vector<std::string> marker_names;  // N names, or empty
  std::optional<Eigen::VectorXd> base;    // else: mean of every utterance's leading silence
  int base_skip_tail_frames = 0;  // leave out the last frames of each leading silence (anticipation)
  int max_length_mismatch = 2;    // frames of markers vs alignment that may be cut off the end
};

FaceModelFile train_face_model(const std::vector<AlignedFaceUtterance>& utterances, const FaceTrainOptions& options);

// The lip closure a trained model would have learned from these utterances (its own PCA, tables'
// options, method and MGE ridge): `speechface face closure` adds it to a model trained before it.
LipClosure lip_closure_for(const FaceModelFile& model, const std::vector<AlignedFaceUtterance>& utterances,
                           const ClosureSelection& options, int max_length_mismatch = 2);

}  // namespace speechface::face
