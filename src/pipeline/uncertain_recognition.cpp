#include "pipeline/uncertain_recognition.h"

#include <string>

#include "core/error.h"

namespace speechface::pipeline {

Eigen::MatrixXd expected_face_weights(const face::MappingTables& tables, const hmm::HmmSet& set,
                                      const hmm::LoopPosteriors& posteriors, const StatePath& best,
                                      const Eigen::MatrixXd& best_weights) {
  const Eigen::Index frames = best_weights.rows(), k = best_weights.cols();
  if (posteriors.gamma.rows() != frames || static_cast<Eigen::Index>(best.phone.size()) != frames ||
      static_cast<Eigen::Index>(posteriors.state.size()) != posteriors.gamma.cols())
    throw Error("expected face weights: the posteriors cover " + std::to_string(posteriors.gamma.rows()) +
                " frames, the path " + std::to_string(best.phone.size()) + " and the weights " + std::to_string(frames));
  // Each loop state's V mean (static part).
  Eigen::MatrixXd v_mean(posteriors.gamma.cols(), k);
  for (Eigen::Index g = 0; g < posteriors.gamma.cols(); ++g) {
    const hmm::FrameState& s = posteriors.state[static_cast<std::size_t>(g)];
    v_mean.row(g) = tables.lookup(set.model_name(s.model), s.state, -1, -1, face::BackoffLevel::v)
                        .stats->mean.head(k).transpose();
  }
  Eigen::MatrixXd out = posteriors.gamma * v_mean;
  for (Eigen::Index t = 0; t < frames; ++t) {
    // The best phone's share (any of its states: where a state ends is timing, not a doubt
    // about the phone) takes the best path's own context value, not V means.
    const int best_model = set.find(best.phone[static_cast<std::size_t>(t)]);
    for (Eigen::Index g = 0; g < posteriors.gamma.cols(); ++g) {
      if (posteriors.state[static_cast<std::size_t>(g)].model != best_model) continue;
      out.row(t) += posteriors.gamma(t, g) * (best_weights.row(t) - v_mean.row(g));
    }
  }
  return out;
}

}  // namespace speechface::pipeline
