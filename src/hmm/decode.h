// Viterbi decoding: forced alignment with a known phone sequence, and free phone
// recognition (phone loop + bigram). Both are pure functions of their arguments:
// deterministic, no state kept between calls, safe to call from several threads.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "hmm/bigram.h"
#include "hmm/hmm_set.h"

namespace speechface::hmm {

struct FrameState {
  int model;  // index into the HmmSet
  int state;  // 0-based emitting state
  bool operator==(const FrameState&) const = default;
};

struct DecodeOptions {
  double lm_scale = 5.0;            // weight of the bigram's log-probabilities
  double insertion_penalty = 0.0;   // added (log domain) for every phone entered
  double beam = 250.0;              // log-likelihood below the frame's best that is pruned
  // Recognition keeps back pointers only for the frames whose state is still undecided:
  // every `traceback_interval` frames it traces all live hypotheses back, and the part
  // where they have merged is final (partial traceback; the result equals full Viterbi).
  // Should they not merge within `max_undecided_frames` (30 s, which real speech never
  // needs), the best hypothesis decides and the others are dropped, so memory stays
  // bounded for recordings of any length.
  int traceback_interval = 50;
  int max_undecided_frames = 3000;
};

// One phone of a decoded path: frames [begin, end).
struct PhoneSegment {
  int model;
  int begin, end;
  bool operator==(const PhoneSegment&) const = default;
};

// Both views of one path (a phone may repeat, so frames alone cannot always be split).
struct DecodedPath {
  std::vector<FrameState> frames;
  std::vector<PhoneSegment> phones;
  double log_likelihood = 0.0;  // of the best path (recognition: LM and penalties included)
};

// The state of every frame. `phones` are model names (stress digits are folded when
// the set has no model of that name: "AH0" -> "AH"); an optional silence is allowed
// at either end (when the set has a silence model), tee models (sp) may be skipped.
// Throws Error for an empty sequence, an unknown phone, or too few frames.
std::vector<FrameState> force_align(const HmmSet& set, const Eigen::MatrixXf& features,
                                    const std::vector<std::string>& phones);
DecodedPath force_align_path(const HmmSet& set, const Eigen::MatrixXf& features,
                             const std::vector<std::string>& phones);

// Content unknown: the best path through a loop of all models weighted by the bigram
// (Viterbi, beam-pruned). A tee model's entry -> exit arc is not used inside the loop.
std::vector<FrameState> recognize(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                                  const DecodeOptions& options);
DecodedPath recognize_path(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                           const DecodeOptions& options);

// How sure free recognition is of each frame: the posterior of every state of the phone
// loop (forward-backward over the same loop and bigram `recognize` searches), with every
// log score scaled by `scale` first. At 1 the posteriors are nearly the Viterbi path's 0 / 1;
// smaller scales undo the overconfidence of frame-independent acoustics.
struct LoopPosteriors {
  Eigen::MatrixXd gamma;          // frames x loop states, rows sum to 1
  std::vector<FrameState> state;  // what each column is
};
LoopPosteriors loop_posteriors(const HmmSet& set, const PhoneBigram& bigram, const Eigen::MatrixXf& features,
                               const DecodeOptions& options, double scale);

}  // namespace speechface::hmm
