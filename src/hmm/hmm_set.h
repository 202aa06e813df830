// A set of phone HMMs in HTK's layout: model `m` has N emitting states (pool indices
// into states()) and an (N+2)x(N+2) transition matrix whose row 0 is the non-emitting
// entry and whose last column is the non-emitting exit. States and transition matrices
// live in pools so that HTK's tied ~s / ~t macros keep their sharing.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/phones.h"
#include "hmm/gmm.h"

namespace speechface::hmm {

struct HmmModel {
  std::string name;
  std::vector<int> states;  // pool index of each emitting state, in order
  int transition = -1;      // pool index of the transition matrix
  int emitting_count() const { return static_cast<int>(states.size()); }
};

struct StateEntry {
  Gmm gmm;
  std::string macro;  // ~s name when shared/named, empty when inline
};

struct TransitionEntry {
  Eigen::MatrixXd probs;  // linear probabilities, rows sum to 1 (the exit row is 0)
  std::string macro;      // ~t name when named, empty when inline
};

class HmmSet {
 public:
  explicit HmmSet(int dimension = 0) : dimension_(dimension) {}

  int dimension() const { return dimension_; }
  int model_count() const { return static_cast<int>(models_.size()); }
  const std::string& model_name(int model) const { return models_.at(model).name; }
  const HmmModel& model(int m) const { return models_.at(m); }
  int find(const std::string& name) const;  // -1 when absent

  const std::vector<StateEntry>& states() const { return states_; }
  const std::vector<TransitionEntry>& transitions() const { return transitions_; }
  StateEntry& state(int s) { return states_.at(s); }
  TransitionEntry& transition(int t) { return transitions_.at(t); }
  int add_state(StateEntry s);
  int add_transition(TransitionEntry t);
  int add_model(HmmModel m);  // throws Error on a duplicate name or bad indices

  // HTK ~v "varFloor1": the floor applied after every re-estimation (empty = none).
  Eigen::VectorXd variance_floor;
  // "~o" header: feature kind written between <NULLD> and <DIAGC> ("USER": our own).
  std::string parameter_kind = "USER";
  // Models with a special role (looked up by name; -1 when the set has none).
  PauseNames pauses;  // the silence and the optional short pause (a tee model), by the names trained
  int silence_model() const { return find(pauses.silence); }
  int short_pause_model() const { return find(pauses.short_pause); }
  // `model` is the silence or the short pause (no speech in it).
  bool is_pause(int model) const { return model >= 0 && (model == silence_model() || model == short_pause_model()); }

  std::vector<Gmm> pool_gmms() const;  // the state pool's densities, for GmmScorer
  // Throws Error when any part is inconsistent (dimensions, weights, transition rows).
  void validate() const;

 private:
  int dimension_;
  std::vector<HmmModel> models_;
  std::vector<StateEntry> states_;
  std::vector<TransitionEntry> transitions_;
};

// Left-to-right prototype of `emitting` states (self 0.6, next 0.4), with optional
// skip (i -> i+2) and back (last -> first) arcs as HTK's silence model uses, and an
// optional entry -> exit arc (a "tee" model that may consume no frame).
Eigen::MatrixXd left_to_right_transitions(int emitting, bool skip_and_back = false, double tee = 0.0);

}  // namespace speechface::hmm
