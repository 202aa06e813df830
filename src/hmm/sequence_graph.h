// The composite HMM of one utterance: the models of a known phone sequence joined
// end to end, with the non-emitting entry/exit states folded into the arcs. Shared by
// Baum-Welch training and forced alignment.
#pragma once
#include <string>
#include <vector>

#include "hmm/gmm.h"
#include "hmm/hmm_set.h"

namespace speechface::hmm {

// One transition-matrix cell an arc's probability is made of (for re-estimation).
struct TransitionRef {
  int matrix;  // pool index
  int row, col;
};

struct SequenceGraph {
  struct Node {
    int element;         // position in the sequence
    int model;           // model index
    int state;           // 0-based emitting state within the model
    int pdf;             // state pool index
  };
  struct Arc {
    int from, to;        // node indices; -1 = utterance start (from) / end (to)
    double log_prob;
    std::vector<TransitionRef> refs;
  };
  std::vector<Node> nodes;
  std::vector<Arc> arcs;  // sorted by `to`, start arcs and end arcs included
  int min_frames = 0;     // fewest frames any path needs
};

struct SequenceElement {
  int model;
  bool optional = false;  // may be left out (the leading / trailing silence)
};

// Throws Error when the sequence is empty.
SequenceGraph build_sequence_graph(const HmmSet& set, const std::vector<SequenceElement>& sequence);

// The model a phone name stands for: the set's model of that name, else of its name with
// stress folded ("AH0" -> "AH"); -1 when neither.
int phone_model(const HmmSet& set, const std::string& phone);

// Maps phone names to models (phone_model), adding an optional silence at either end when the set
// has one and the sequence does not already start / end with it. Throws Error naming
// the first phone without a model (`what` says whose sequence it is).
std::vector<SequenceElement> sequence_elements(const HmmSet& set, const std::vector<std::string>& phones,
                                               const std::string& what);

// log b(x_t) for every frame and every distinct state of the graph: frames x nodes
// (nodes sharing a state share the value).
Eigen::MatrixXd node_log_likelihoods(const SequenceGraph& g, const GmmScorer& scorer, const Eigen::MatrixXf& features);

// The best path: its node for every frame. Throws Error when no path fits (`what`
// names the utterance): too few frames for the sequence.
std::vector<int> viterbi_path(const SequenceGraph& g, const Eigen::MatrixXd& node_ll, const std::string& what,
                              double* log_likelihood = nullptr);

// Throws Error unless `frames` can hold the sequence.
void require_frames(const SequenceGraph& g, long frames, const std::string& what);

}  // namespace speechface::hmm
