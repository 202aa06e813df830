// The linear system behind maximum-likelihood parameter generation (Tokuda et al. 2000) for
// one face parameter: with per-frame Gaussians over [c, delta c, delta^2 c], the trajectory
// c maximising the likelihood solves (W' P W) c = W' P mu. W' P W is symmetric with
// bandwidth 2 (the windows span three frames), so it is kept as three diagonals and
// factored as L D L' in O(frames): a few numbers per frame, which matters for a 30-minute
// recording. Used by synthesis (solve for the means' trajectory) and by MGE training
// (solve for the trajectory each single mean contributes).
#pragma once
#include <Eigen/Core>
#include <vector>

namespace speechface::face {

class MlpgSystem {
 public:
  // precision: frames x 3 (static, delta, delta-delta), all > 0 and finite (checked).
  explicit MlpgSystem(const Eigen::MatrixXd& precision);

  Eigen::Index frames() const { return static_cast<Eigen::Index>(diag_.size()); }
  // Adds `scale` x (W' P) e_{t,w} to rhs: what a mean of 1 at frame t, window w
  // (0 static, 1 delta, 2 delta-delta) contributes to the right-hand side W' P mu.
  void add_mean(Eigen::Index t, int window, double scale, Eigen::VectorXd& rhs) const;
  // W' P mu for per-frame means mu (frames x 3).
  Eigen::VectorXd weighted_means(const Eigen::MatrixXd& mean) const;
  // (W' P W)^-1 rhs.
  Eigen::VectorXd solve(Eigen::VectorXd rhs) const;

 private:
  Eigen::MatrixXd precision_;
  std::vector<double> l1_, l2_, diag_;  // L's two sub-diagonals and D
};

}  // namespace speechface::face
