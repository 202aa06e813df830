// The train_face job (METHOD.md parts 4 and 6): forced alignment of every training utterance
// with the phone HMMs, its stabilised face markers on the 100 Hz feature frames, then PCA,
// visemes, the V / SV / PSV tables, their MGE means and the method chosen by cross-validation
// (face/training.h). Reads train.list only: the open set never shapes the model.
#pragma once
#include <functional>
#include <string>

#include "corpus/corpus.h"
#include "face/model_file.h"
#include "face/training.h"
#include "hmm/phone_model.h"

namespace speechface::pipeline {

struct TrainFaceOptions {
  // Silence phones and marker names are taken from the corpus. A selection of fewer than 2
  // folds is none (`face train --folds 0`): the options' method, shrinkage and ridge are kept.
  face::FaceTrainOptions face;
  int threads = 0;
  // Called once per aligned utterance (from worker threads, one at a time).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// The options `face train` uses unless told otherwise: 5 components, cross-validated selection.
TrainFaceOptions default_train_face_options();

face::FaceModelFile train_face(const corpus::Corpus& corpus, const hmm::PhoneModel& phones, TrainFaceOptions options);

// Its first step: every train.list utterance forced-aligned, with its markers on the 100 Hz
// feature frames (`progress` as above).
std::vector<face::AlignedFaceUtterance> align_training_faces(const corpus::Corpus& corpus, const hmm::PhoneModel& phones,
                                                             int threads,
                                                             const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace speechface::pipeline
