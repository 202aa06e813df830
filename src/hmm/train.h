// Training phone HMMs the way HTK does: HCompV flat start (or HInit Viterbi segmental
// initialisation when the labels carry times), HERest embedded Baum-Welch over whole
// utterances, HHEd-style mixture splitting with re-estimation between splits.
// The E-step runs on several threads; utterances are accumulated in fixed blocks and
// the blocks summed in order, so results do not depend on the thread count.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hmm/hmm_set.h"

namespace speechface::hmm {

struct TrainingUtterance {
  std::string name;
  Eigen::MatrixXf features;         // frames x dimension
  std::vector<std::string> phones;  // model names, in order
  // Optional frame segments [begin, end) of each phone (time-labelled corpora);
  // empty when the labels carry no times (flat start).
  std::vector<std::pair<int, int>> segments;
  // With segments: each phone's labelled start in HTK units of 100 ns, unrounded to frames
  // (what boundary offsets are measured against).
  std::vector<int64_t> label_starts;
};

struct IterationReport {
  std::string stage;   // "flat-start", "init", "mixtures 2", ...
  int mixtures = 1;
  int iteration = 0;   // 1-based within the stage
  int iterations = 0;  // of the stage
  double log_likelihood_per_frame = 0.0;  // of the model before this update
  long frames = 0;
  int utterances = 0;
  double seconds = 0.0;
  std::string summary() const;  // "STAGE, M mix, iteration I/N: log-likelihood/frame L (S s)"
};

struct TrainingOptions {
  int mixtures = 32;            // most components per state (1, 2, 4, ... up to this)
  int iterations = 6;           // Baum-Welch iterations per stage
  int threads = 0;              // 0 = all hardware threads
  double variance_floor_fraction = 0.01;  // of the global variance (HCompV -f 0.01)
  // After the single-Gaussian flat-start passes: force-align, re-initialise every model
  // from its aligned segments (HInit-style), and re-estimate again at one Gaussian.
  bool realign = true;
  // Mixture splitting stops for a state once it would have fewer than this many expected
  // training frames per component (0: every state gets `mixtures`). Rare phones then keep
  // few, well-estimated Gaussians while frequent ones get many. 32 / 40 were chosen on the
  // held-out tenth of the LJ Speech training clips (docs/benchmarks.md), not on its test.
  double min_frames_per_component = 40.0;
  // >= 0: where the labels carry times, Baum-Welch keeps each phone's states within its
  // labelled segment widened by this many frames (an utterance whose confined graph has no
  // path stays free). -1: free, HERest's embedded re-estimation. Confined, the alignments
  // keep to the labels' convention of where a phone starts instead of drifting to wherever
  // the spectrum changes, but the models recognise other voices worse, so free is the
  // default. On the generated corpus (docs/benchmarks.md, "Phone boundaries"): phone starts
  // within 20 ms on held-out folds of its training list 85.5 % free, 89.5 % at 2 frames (the
  // best of 2, 3, 4, 6); with the boundary offsets 91.5 / 92.9 %; recognition of two other
  // espeak-ng voices 58.2 / 72.6 %Acc free, 57.3 / 67.8 % at 2 frames.
  int segment_tolerance = -1;
  PauseNames pauses;  // which of the labels' phones are the silence and the short pause
  std::function<void(const IterationReport&)> progress;  // called after every iteration
};

// The models named in the training labels (in first-seen order, silence first), with
// single-Gaussian states at the global mean / variance, variance floor set.
HmmSet flat_start(const std::vector<TrainingUtterance>& data, const TrainingOptions& options);

// HInit-like: for every model, uniform segmentation then Viterbi re-segmentation of
// its labelled segments; models without segments keep their current parameters.
void viterbi_initialise(HmmSet& set, const std::vector<TrainingUtterance>& data, int iterations = 5);

struct ReestimationResult {
  double log_likelihood = 0.0;  // total, of the model before the update
  long frames = 0;
  int utterances = 0;
  std::vector<double> state_occupancy;  // per pool state, expected frames (of the model before the update)
};

// One embedded Baum-Welch iteration over all utterances (E-step on `threads`).
// segment_tolerance >= 0: see TrainingOptions. Throws Error naming an utterance that cannot
// be aligned (too few frames).
ReestimationResult baum_welch_iteration(HmmSet& set, const std::vector<TrainingUtterance>& data, int threads,
                                        int segment_tolerance = -1);

// The whole recipe: flat start or Viterbi init, then Baum-Welch stages at 1, 2, 4, ...
// up to `options.mixtures` components.
HmmSet train_hmms(const std::vector<TrainingUtterance>& data, const TrainingOptions& options);

// How many iterations (progress reports) train_hmms makes on `data`.
int training_steps(const std::vector<TrainingUtterance>& data, const TrainingOptions& options);

}  // namespace speechface::hmm
