#include "hmm/hmm_set.h"

#include <cmath>

#include "core/error.h"

namespace speechface::hmm {

int HmmSet::find(const std::string& name) const {
  for (int m = 0; m < model_count(); ++m)
    if (models_[m].name == name) return m;
  return -1;
}

int HmmSet::add_state(StateEntry s) {
  states_.push_back(std::move(s));
  return static_cast<int>(states_.size()) - 1;
}

int HmmSet::add_transition(TransitionEntry t) {
  transitions_.push_back(std::move(t));
  return static_cast<int>(transitions_.size()) - 1;
}

int HmmSet::add_model(HmmModel m) {
  if (m.name.empty()) throw Error("HMM set: a model has no name");
  if (find(m.name) >= 0) throw Error("HMM set: model \"" + m.name + "\" defined twice");
  if (m.states.empty()) throw Error("HMM set: model \"" + m.name + "\" has no emitting state");
  for (int s : m.states)
    if (s < 0 || s >= static_cast<int>(states_.size()))
      throw Error("HMM set: model \"" + m.name + "\" refers to a missing state");
  if (m.transition < 0 || m.transition >= static_cast<int>(transitions_.size()))
    throw Error("HMM set: model \"" + m.name + "\" refers to a missing transition matrix");
  const auto n = transitions_[m.transition].probs.rows();
  if (n != m.emitting_count() + 2)
    throw Error("HMM set: model \"" + m.name + "\" has " + std::to_string(m.emitting_count()) +
                " emitting states but a " + std::to_string(n) + "x" + std::to_string(n) + " transition matrix");
  models_.push_back(std::move(m));
  return model_count() - 1;
}

std::vector<Gmm> HmmSet::pool_gmms() const {
  std::vector<Gmm> out;
  out.reserve(states_.size());
  for (const StateEntry& s : states_) out.push_back(s.gmm);
  return out;
}

void HmmSet::validate() const {
  for (std::size_t s = 0; s < states_.size(); ++s) {
    const Gmm& g = states_[s].gmm;
    const std::string where = "HMM set: state " + std::to_string(s) +
                              (states_[s].macro.empty() ? "" : " (\"" + states_[s].macro + "\")");
    if (g.size() == 0 || g.weights.size() != g.components.size()) throw Error(where + ": no mixture components");
    double sum = 0.0;
    for (int m = 0; m < g.size(); ++m) {
      sum += g.weights[m];
      const Gaussian& c = g.components[m];
      if (c.mean.size() != dimension_ || c.variance.size() != dimension_)
        throw Error(where + ": vector size differs from the set's " + std::to_string(dimension_));
      // Written so that NaN fails too: NaN compares false with everything.
      if (!(c.variance.array() > 0.0).all() || !c.variance.allFinite())
        throw Error(where + ": a variance is not a positive finite number");
      if (!c.mean.allFinite()) throw Error(where + ": a mean is not a finite number");
      if (!std::isfinite(c.gconst)) throw Error(where + ": GCONST is not a finite number");
      if (!(g.weights[m] >= 0.0 && g.weights[m] <= 1.0))
        throw Error(where + ": mixture weight " + std::to_string(m + 1) + " is not in [0, 1]");
    }
    if (std::abs(sum - 1.0) > 1e-3) throw Error(where + ": mixture weights sum to " + std::to_string(sum));
  }
  for (const HmmModel& m : models_) {
    const Eigen::MatrixXd& a = transitions_[m.transition].probs;
    for (Eigen::Index r = 0; r + 1 < a.rows(); ++r) {
      if (!(a.row(r).array() >= 0.0).all() || !(std::abs(a.row(r).sum() - 1.0) <= 1e-3))
        throw Error("HMM set: model \"" + m.name + "\": transition row " + std::to_string(r + 1) +
                    " does not sum to 1");
    }
  }
}

Eigen::MatrixXd left_to_right_transitions(int emitting, bool skip_and_back, double tee) {
  const int n = emitting + 2;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a(0, 1) = 1.0 - tee;
  if (tee > 0.0) a(0, n - 1) = tee;
  for (int i = 1; i <= emitting; ++i) {
    a(i, i) = 0.6;
    a(i, i + 1) = 0.4;
  }
  if (skip_and_back && emitting >= 3) {
    // HTK tutorial's silence: 2 -> 4 skip and 4 -> 2 back, so long pauses and noise fit.
    a(1, 1) = 0.6, a(1, 2) = 0.3, a(1, 3) = 0.1;
    a(emitting, emitting) = 0.6, a(emitting, 1) = 0.1, a(emitting, emitting + 1) = 0.3;
  }
  return a;
}

}  // namespace speechface::hmm
