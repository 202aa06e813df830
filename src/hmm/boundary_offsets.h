// Where forced alignment puts a phone's start, against where time-labelled training data puts
// it. An HMM boundary falls where the spectrum changes; a labeller, or a synthesiser's event
// times, follows a convention of its own (a voiceless stop's closure, its burst). The mean
// difference for each phone, after silence or after speech, and after each left neighbour is
// learnt from the training utterances that carry times, and taken off the phone starts a model writes in labels (`hmm align`,
// `hmm recognize`). Frames are not moved, so neither is the animation: the face tables were
// learnt on the same uncorrected alignments (docs/hmm-format.md, boundaries.json).
#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hmm/decode.h"
#include "hmm/hmm_set.h"
#include "hmm/labels.h"
#include "hmm/train.h"

namespace speechface::hmm {

struct BoundaryOffsets {
  struct Mean {
    double mean_ms = 0.0;  // aligned minus labelled start
    int count = 0;
  };
  struct Phone {
    Mean all;
    // After a silence model (sil, sp) or after speech; count 0 where none was seen. A phone
    // after silence starts at the speech onset, after speech at a spectral change, so the two
    // conventions differ most, and the split needs no phone inventory.
    Mean after_silence, after_speech;
    std::map<std::string, Mean> after;  // by left neighbour (model name)
  };
  // Pseudo-count of the shrinkage: a pair's mean is pulled toward its phone's mean after
  // silence or after speech, that toward the phone's mean, a phone's toward 0, as if
  // `shrinkage` starts at those values had been seen too.
  double shrinkage = 0.0;
  // Starts further than this (ms) from their labels were left out of the means: there the
  // alignment failed (a word pulled into its silence), which says nothing of a convention.
  // 0: none was left out.
  double outlier_ms = 0.0;
  std::map<std::string, Phone> phones;

  bool empty() const { return phones.empty(); }
  // How late (ms, negative: early) an aligned start of `phone` after `left` lies;
  // `after_silence`: `left` is a silence model.
  double offset_ms(const std::string& left, const std::string& phone, bool after_silence) const;

  nlohmann::json to_json() const;
  // Errors name `where` and the entry.
  static BoundaryOffsets from_json(const nlohmann::json& j, const std::string& where);
};

struct BoundaryError {
  int utterance = 0;  // index into the data it was measured on
  std::string left, phone;
  double error_ms = 0.0;  // aligned start minus labelled start
  bool after_silence = false;  // `left` is the set's silence or short-pause model
};

// Every phone start after the first, in the utterances whose labels carry times, as `set`
// force-aligns them (starts at window-centre times, hmm::label_time_at_frame).
std::vector<BoundaryError> boundary_errors(const HmmSet& set, const std::vector<TrainingUtterance>& data,
                                           int threads);

// The means, with the shrinkage from `shrinkages` and the outlier limit from `outlier_limits`
// (ms, 0 = keep every start) that leave the smallest mean |error| on held-out utterances
// (5-fold cross-validation over utterances; every held-out start is scored, outliers too).
BoundaryOffsets fit_boundary_offsets(const std::vector<BoundaryError>& errors,
                                     const std::vector<double>& shrinkages = {1.0, 2.0, 5.0, 10.0, 20.0},
                                     const std::vector<double>& outlier_limits = {40.0, 60.0, 80.0, 120.0, 0.0});

// How close starts come to their labels once offsets are taken off.
struct BoundaryScore {
  double mean_abs_ms = 0.0;
  double within_20ms = 0.0;  // share, 0..1
};

// A fit measured on the starts it was learnt from: how many, the shrinkage, the score before
// and after; as info.json's record and as the line `hmm train` and `hmm boundaries` print.
struct BoundaryFitReport {
  std::size_t starts = 0;
  double shrinkage = 0.0, outlier_ms = 0.0;
  BoundaryScore before, after;
  nlohmann::json to_json() const;
  std::string summary() const;  // "offsets from N phone starts (shrinkage k ...): ..."
};
BoundaryFitReport report_fit(const std::vector<BoundaryError>& errors, const BoundaryOffsets& offsets);

// Labels of a path: one per phone, or per run of one state (`states`), at the frames'
// window-centre times, each phone start moved by `offsets`. A start moves at most 40 % of
// the way into either neighbouring phone, so every phone keeps a fifth of its length; a
// phone's state labels stretch with its ends.
std::vector<Label> path_labels(const HmmSet& set, const DecodedPath& path, bool states,
                               const BoundaryOffsets& offsets = {});

}  // namespace speechface::hmm
