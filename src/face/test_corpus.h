// TEST-ONLY: a small generated corpus (state paths + markers) whose answers are known, used
// by the face tests. Not part of the library (the module builds only *.cpp files).
//
// Mouths live in a 3-D latent space (open, round, spread) mapped to N markers by a fixed
// random matrix. Each (phone, state) has a target; with coarticulation the target is pulled
// toward the preceding phone's last-state target (strongest in state 0) and the succeeding
// phone's first-state target (strongest in the last state); a Gaussian filter then smooths
// the latent trajectory in time, as real articulators move smoothly.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "face/evaluation.h"
#include "face/training.h"

namespace speechface::face::test {

struct SyntheticOptions {
  int markers = 6;
  int train_utterances = 150;
  int test_utterances = 40;
  double noise_mm = 0.05;        // per coordinate, Gaussian
  double coarticulation = 0.0;   // 0: every (phone, state) is one fixed mouth
  double smoothing_frames = 0;   // Gaussian sigma of the temporal smoothing (0: none)
  unsigned seed = 1;
};

struct SyntheticCorpus {
  std::vector<AlignedFaceUtterance> train, test;
  Eigen::VectorXd closed_face;  // 3N
  std::vector<std::string> phones;  // speech phones
};

inline SyntheticCorpus make_synthetic_corpus(const SyntheticOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto uniform_int = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };

  SyntheticCorpus c;
  const int dim = 3 * o.markers;
  c.closed_face = Eigen::VectorXd(dim);
  for (int i = 0; i < dim; ++i) c.closed_face(i) = 20.0 * normal(rng);
  Eigen::MatrixXd mouth_to_markers(dim, 3);  // mm per latent unit
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < 3; ++j) mouth_to_markers(i, j) = (j == 0 ? 4.0 : 2.0) * normal(rng);

  // 9 speech phones, opening spread over [0.1, 1.3] so that PCA1 separates them.
  c.phones = {"p", "m", "u", "o", "e", "i", "a", "aa", "ae"};
  std::vector<std::array<Eigen::Vector3d, 3>> target(c.phones.size());
  for (std::size_t p = 0; p < c.phones.size(); ++p) {
    const double open = 0.1 + 1.2 * static_cast<double>(p) / static_cast<double>(c.phones.size() - 1);
    const Eigen::Vector3d mid(open, 0.6 * normal(rng), 0.6 * normal(rng));
    target[p] = {0.8 * mid, mid, 0.9 * mid};
  }

  auto make_utterance = [&](const std::string& name) {
    // Phone sequence: sil, 2..6 speech phones, sil. -1 = silence (the closed mouth).
    std::vector<int> seq{-1};
    const int n = uniform_int(2, 6);
    for (int i = 0; i < n; ++i) seq.push_back(uniform_int(0, static_cast<int>(c.phones.size()) - 1));
    seq.push_back(-1);
    auto tgt = [&](int p, int s) -> Eigen::Vector3d { return p < 0 ? Eigen::Vector3d::Zero() : target[p][s]; };

    AlignedFaceUtterance u;
    u.name = name;
    std::vector<Eigen::Vector3d> latent;
    constexpr double pull_prev[3] = {0.6, 0.3, 0.1}, pull_next[3] = {0.1, 0.3, 0.6};
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const bool sil = seq[i] < 0;
      const Eigen::Vector3d prev = i > 0 ? tgt(seq[i - 1], 2) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d next = i + 1 < seq.size() ? tgt(seq[i + 1], 0) : Eigen::Vector3d::Zero();
      for (int s = 0; s < 3; ++s) {
        const int frames = sil ? uniform_int(5, 9) : uniform_int(2, 6);
        Eigen::Vector3d m = tgt(seq[i], s);
        if (!sil) m += o.coarticulation * (pull_prev[s] * prev + pull_next[s] * next);
        for (int f = 0; f < frames; ++f) {
          u.phone.push_back(sil ? "sil" : c.phones[static_cast<std::size_t>(seq[i])]);
          u.state.push_back(s);
          latent.push_back(m);
        }
      }
    }
    const int frames = static_cast<int>(latent.size());
    std::vector<Eigen::Vector3d> smooth = latent;
    if (o.smoothing_frames > 0) {
      const int half = static_cast<int>(std::ceil(3 * o.smoothing_frames));
      for (int t = 0; t < frames; ++t) {
        Eigen::Vector3d acc = Eigen::Vector3d::Zero();
        double wsum = 0;
        for (int d = -half; d <= half; ++d) {
          const int at = std::clamp(t + d, 0, frames - 1);
          const double w = std::exp(-0.5 * d * d / (o.smoothing_frames * o.smoothing_frames));
          acc += w * latent[static_cast<std::size_t>(at)];
          wsum += w;
        }
        smooth[static_cast<std::size_t>(t)] = acc / wsum;
      }
    }
    u.markers.resize(frames, dim);
    for (int t = 0; t < frames; ++t) {
      Eigen::VectorXd f = c.closed_face + mouth_to_markers * smooth[static_cast<std::size_t>(t)];
      for (int i = 0; i < dim; ++i) f(i) += o.noise_mm * normal(rng);
      u.markers.row(t) = f.transpose();
    }
    return u;
  };
  for (int i = 0; i < o.train_utterances; ++i) c.train.push_back(make_utterance("train" + std::to_string(i)));
  for (int i = 0; i < o.test_utterances; ++i) c.test.push_back(make_utterance("test" + std::to_string(i)));
  return c;
}

// The test set as evaluation input, with its true state path (a perfect recogniser).
inline std::vector<EvalUtterance> as_eval_set(const std::vector<AlignedFaceUtterance>& utterances) {
  std::vector<EvalUtterance> out;
  for (const AlignedFaceUtterance& u : utterances) out.push_back({u.name, u.markers, u.phone, u.state});
  return out;
}

}  // namespace speechface::face::test
