// Speaker adaptation of the phone HMMs' means by MLLR (Leggetter & Woodland 1995, as HTK's
// HERest / HVite do it): every Gaussian mean mu of a regression class becomes A mu + b,
// the (A, b) that maximise the likelihood of the adaptation speech along given state paths.
// Block-diagonal A (cepstra, their deltas, delta power: HTK's MLLR BLOCKS) and a ridge
// towards the identity keep the few seconds an animator has from over-fitting; two classes,
// speech and silence, each falling back to one shared transform when it has little data.
// Unsupervised use (recognise, adapt, recognise again): pipeline/speaker.h.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "hmm/bigram.h"
#include "hmm/decode.h"
#include "hmm/hmm_set.h"

namespace speechface::hmm {

struct AdaptationOptions {
  // Below this many speech frames (1 s) nothing is adapted: the unadapted model is used.
  int min_frames = 100;
  // A class (speech / silence) with fewer frames shares the transform of all frames.
  int min_class_frames = 300;
  // Pull towards the identity transform, in frames (a prior worth this many frames).
  double ridge_frames = 50;
  int passes = 1;  // unsupervised: recognise -> adapt -> recognise, this many adapt steps
  // Feature blocks [begin, end) adapted with their own square part of A.
  std::vector<std::pair<int, int>> blocks{{0, 12}, {12, 24}, {24, 25}};
};

struct AdaptationReport {
  bool adapted = false;
  std::string reason;       // why not, when not adapted
  long frames = 0;          // frames the transform was estimated from (speech + silence)
  long speech_frames = 0;
  double log_likelihood_before = 0, log_likelihood_after = 0;  // per frame, along the path
};

// The means of `set` adapted to `features` along `paths` (one per utterance, a state per
// frame). Returns `set` unchanged (report.adapted false, with the reason) when there is
// too little speech.
HmmSet adapt_means(const HmmSet& set, const std::vector<const Eigen::MatrixXf*>& features,
                   const std::vector<std::vector<FrameState>>& paths, const AdaptationOptions& options,
                   AdaptationReport* report = nullptr);

}  // namespace speechface::hmm
