// Test-only: utterances drawn from a known HMM set, so training and decoding can be
// checked against the truth (boundaries, model parameters). Header-only, used by *_test.cpp.
#pragma once
#include <random>
#include <string>
#include <vector>

#include "hmm/hmm_set.h"
#include "hmm/train.h"

namespace speechface::hmm::testdata {

// Phones "sil", "a", "b", "c", "d" with 3 states each, well separated means in `dim`
// dimensions, unit-ish variances.
inline HmmSet true_models(int dim = 4) {
  HmmSet set(dim);
  const std::vector<std::string> names{"sil", "a", "b", "c", "d"};
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const std::string& name : names) {
    HmmModel m;
    m.name = name;
    for (int s = 0; s < 3; ++s) {
      Gaussian g;
      g.mean = Eigen::VectorXd(dim);
      for (int i = 0; i < dim; ++i) g.mean[i] = 4.0 * n01(rng);
      g.variance = Eigen::VectorXd::Constant(dim, 1.0);
      g.update_gconst();
      m.states.push_back(set.add_state({Gmm{{1.0}, {g}}, ""}));
    }
    m.transition = set.add_transition({left_to_right_transitions(3), ""});
    set.add_model(std::move(m));
  }
  return set;
}

struct Synthetic {
  TrainingUtterance utterance;
  std::vector<int> state_frames;  // frames spent in each state, in order (3 per phone)
};

// Draws an utterance of `phones`, each state lasting 2..7 frames.
inline Synthetic draw(const HmmSet& set, const std::vector<std::string>& phones, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> duration(2, 7);
  std::normal_distribution<double> n01(0.0, 1.0);
  Synthetic out;
  out.utterance.name = "synthetic-" + std::to_string(seed);
  std::vector<Eigen::VectorXf> rows;
  for (const std::string& p : phones) {
    const HmmModel& m = set.model(set.find(p));
    const int begin = static_cast<int>(rows.size());
    for (int s : m.states) {
      const Gaussian& g = set.states()[s].gmm.components[0];
      const int d = duration(rng);
      out.state_frames.push_back(d);
      for (int f = 0; f < d; ++f) {
        Eigen::VectorXf x(set.dimension());
        for (int i = 0; i < set.dimension(); ++i)
          x[i] = static_cast<float>(g.mean[i] + std::sqrt(g.variance[i]) * n01(rng));
        rows.push_back(x);
      }
    }
    out.utterance.phones.push_back(p);
    out.utterance.segments.emplace_back(begin, static_cast<int>(rows.size()));
  }
  out.utterance.features.resize(static_cast<Eigen::Index>(rows.size()), set.dimension());
  for (std::size_t r = 0; r < rows.size(); ++r) out.utterance.features.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  return out;
}

// A small training set: `count` utterances of random phone strings framed by silence.
inline std::vector<TrainingUtterance> corpus(const HmmSet& set, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> phone(1, set.model_count() - 1), length(3, 8);
  std::vector<TrainingUtterance> out;
  for (int u = 0; u < count; ++u) {
    std::vector<std::string> phones{"sil"};
    const int n = length(rng);
    for (int i = 0; i < n; ++i) phones.push_back(set.model_name(phone(rng)));
    phones.push_back("sil");
    out.push_back(draw(set, phones, seed * 1000u + static_cast<unsigned>(u)).utterance);
  }
  return out;
}

}  // namespace speechface::hmm::testdata
