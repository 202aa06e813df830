// Face parameters (METHOD.md part 4): PCA of marker frames around the CLOSED-MOUTH face.
// A frame is a 3N-vector of N face markers, marker-major: x1 y1 z1 x2 y2 z2 ... (mm,
// head motion removed). The weights alpha = U^T (f - base) are the face parameters PCA_q.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace speechface::face {

struct PcaFaceBasis {
  Eigen::VectorXd base;               // mu_f: the 3N closed-mouth face (not the average)
  Eigen::MatrixXd components;         // 3N x K, orthonormal columns U (signed: mean weight >= 0)
  Eigen::VectorXd eigenvalues;        // all 3N eigenvalues of dF^T dF, descending
  std::vector<double> contribution;   // per kept component: eigenvalue / sum of all
  Eigen::VectorXd weight_min, weight_max;  // PCA_q_min / PCA_q_max over the training frames
  std::vector<std::string> marker_names;   // N names (may be empty in tests)
  int training_frames = 0;            // frames the PCA itself saw (after subsampling)

  int num_components() const { return static_cast<int>(components.cols()); }
  int frame_size() const { return static_cast<int>(base.size()); }
  Eigen::VectorXd project(const Eigen::VectorXd& face) const;         // -> K weights
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& weights) const;  // -> 3N face
  Eigen::MatrixXd project_frames(const Eigen::MatrixXd& frames) const;       // rows = frames
  Eigen::MatrixXd reconstruct_frames(const Eigen::MatrixXd& weights) const;  // rows = frames
  // The paper's PCA'_q+ / PCA'_q- in real face space: base + U_q * PCA_q_max (or _min), the
  // two extreme faces of component q that the rig turns into difference shapes.
  Eigen::VectorXd extreme_face(int q, bool at_max) const;
};

struct PcaOptions {
  int subsample = 10;        // use every n-th frame for the eigen-decomposition (paper: 10)
  int components = 5;        // K; ignored when min_contribution > 0
  double min_contribution = 0;  // > 0: the smallest K whose cumulative contribution reaches it
};

// frames: rows = frames (all training frames, concatenated), cols = 3N. The decomposition
// uses every options.subsample-th row; weight_min/max cover every row. Throws Error on
// non-finite values, size mismatches or fewer frames than needed.
PcaFaceBasis fit_pca(const Eigen::MatrixXd& frames, const Eigen::VectorXd& base, const PcaOptions& options);

// The closed-mouth base face: the mean of the first leading_frames[u] rows of every
// utterance's frames[u] (the frames inside its leading silence). Throws Error when no
// utterance contributes a frame.
Eigen::VectorXd closed_mouth_base(const std::vector<Eigen::MatrixXd>& frames,
                                  const std::vector<int>& leading_frames);

// How many frames at the start of a per-frame phone sequence belong to silence phones.
int leading_silence_frames(const std::vector<std::string>& phone_per_frame,
                           const std::vector<std::string>& silence_phones);

}  // namespace speechface::face
