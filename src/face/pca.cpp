#include "face/pca.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace speechface::face {

Eigen::VectorXd PcaFaceBasis::project(const Eigen::VectorXd& face) const {
  if (face.size() != base.size())
    throw Error("face frame has " + std::to_string(face.size()) + " values, the face model expects " +
                std::to_string(base.size()));
  return components.transpose() * (face - base);
}

Eigen::VectorXd PcaFaceBasis::reconstruct(const Eigen::VectorXd& weights) const {
  if (weights.size() != components.cols())
    throw Error("got " + std::to_string(weights.size()) + " face parameters, the face model has " +
                std::to_string(components.cols()) + " components");
  return base + components * weights;
}

Eigen::MatrixXd PcaFaceBasis::project_frames(const Eigen::MatrixXd& frames) const {
  if (frames.cols() != base.size())
    throw Error("marker frames have " + std::to_string(frames.cols()) + " columns, the face model expects " +
                std::to_string(base.size()));
  return (frames.rowwise() - base.transpose()) * components;
}

Eigen::MatrixXd PcaFaceBasis::reconstruct_frames(const Eigen::MatrixXd& weights) const {
  if (weights.cols() != components.cols())
    throw Error("face parameter track has " + std::to_string(weights.cols()) + " columns, the face model has " +
                std::to_string(components.cols()) + " components");
  return (weights * components.transpose()).rowwise() + base.transpose();
}

Eigen::VectorXd PcaFaceBasis::extreme_face(int q, bool at_max) const {
  if (q < 0 || q >= components.cols())
    throw Error("component " + std::to_string(q) + " does not exist (the face model has " +
                std::to_string(components.cols()) + ")");
  return base + components.col(q) * (at_max ? weight_max(q) : weight_min(q));
}

namespace {

void require_finite(const Eigen::MatrixXd& frames) {
  for (Eigen::Index r = 0; r < frames.rows(); ++r)
    for (Eigen::Index c = 0; c < frames.cols(); ++c)
      if (!std::isfinite(frames(r, c)))
        throw Error("marker frame " + std::to_string(r) + ", value " + std::to_string(c) +
                    " is not a finite number (a gap in the markers must be filled before PCA)");
}

}  // namespace

PcaFaceBasis fit_pca(const Eigen::MatrixXd& frames, const Eigen::VectorXd& base, const PcaOptions& options) {
  const Eigen::Index dim = frames.cols();
  if (dim == 0 || dim % 3 != 0)
    throw Error("marker frames must have 3 values per marker, got " + std::to_string(dim) + " columns");
  if (base.size() != dim)
    throw Error("base face has " + std::to_string(base.size()) + " values, frames have " + std::to_string(dim));
  if (options.subsample < 1) throw Error("PCA subsample step must be >= 1");
  require_finite(frames);
  if (!base.allFinite()) throw Error("base face contains a non-finite value");

  // Every subsample-th frame, as the paper does (neighbouring 100 Hz frames are nearly equal).
  const Eigen::Index used = (frames.rows() + options.subsample - 1) / options.subsample;
  if (used < 1) throw Error("PCA needs at least one marker frame");
  Eigen::MatrixXd diff(used, dim);
  for (Eigen::Index i = 0; i < used; ++i) diff.row(i) = frames.row(i * options.subsample) - base.transpose();

  // C_f = dF dF^T in the paper's column-per-frame notation: 3N x 3N, symmetric.
  const Eigen::MatrixXd scatter = diff.transpose() * diff;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(scatter);
  if (solver.info() != Eigen::Success) throw Error("PCA eigen-decomposition did not converge");

  PcaFaceBasis model;
  model.base = base;
  model.training_frames = static_cast<int>(used);
  model.eigenvalues = solver.eigenvalues().reverse().cwiseMax(0.0);  // descending; clamp round-off
  const Eigen::MatrixXd vectors = solver.eigenvectors().rowwise().reverse();
  const double total = model.eigenvalues.sum();

  int keep = options.components;
  if (options.min_contribution > 0) {
    if (options.min_contribution > 1) throw Error("PCA cumulative contribution must be in (0, 1]");
    double cumulative = 0;
    keep = 0;
    while (keep < dim) {
      cumulative += total > 0 ? model.eigenvalues(keep) / total : 1.0;
      ++keep;
      if (cumulative >= options.min_contribution - 1e-12) break;
    }
  }
  if (keep < 1 || keep > dim)
    throw Error("PCA components must be between 1 and " + std::to_string(dim) + " (3 x markers), got " +
                std::to_string(keep));

  model.components = vectors.leftCols(keep);
  // An eigenvector's sign is arbitrary: orient each so that the training frames lie on its
  // positive side on average (the base is the closed mouth, so opening the mouth raises PCA1),
  // falling back to "largest-magnitude entry positive"; the same data gives the same file.
  for (int q = 0; q < keep; ++q) {
    const double mean_weight = (diff * model.components.col(q)).mean();
    const double scale = std::sqrt(std::max(model.eigenvalues(q), 0.0) / static_cast<double>(used));
    bool flip = mean_weight < 0;
    if (std::abs(mean_weight) <= 1e-9 * std::max(scale, 1e-300)) {
      Eigen::Index at = 0;
      model.components.col(q).cwiseAbs().maxCoeff(&at);
      flip = model.components(at, q) < 0;
    }
    if (flip) model.components.col(q) *= -1.0;
    model.contribution.push_back(total > 0 ? model.eigenvalues(q) / total : 0.0);
  }
  const Eigen::MatrixXd weights = model.project_frames(frames);
  model.weight_min = weights.colwise().minCoeff().transpose();
  model.weight_max = weights.colwise().maxCoeff().transpose();
  return model;
}

Eigen::VectorXd closed_mouth_base(const std::vector<Eigen::MatrixXd>& frames, const std::vector<int>& leading_frames) {
  if (frames.size() != leading_frames.size())
    throw Error("closed-mouth base: " + std::to_string(frames.size()) + " utterances but " +
                std::to_string(leading_frames.size()) + " leading-silence lengths");
  Eigen::VectorXd sum;
  long count = 0;
  for (std::size_t u = 0; u < frames.size(); ++u) {
    const Eigen::Index n = std::min<Eigen::Index>(leading_frames[u], frames[u].rows());
    if (n <= 0) continue;
    if (sum.size() == 0) sum = Eigen::VectorXd::Zero(frames[u].cols());
    if (frames[u].cols() != sum.size())
      throw Error("closed-mouth base: utterance " + std::to_string(u) + " has " + std::to_string(frames[u].cols()) +
                  " marker values per frame, the others " + std::to_string(sum.size()));
    sum += frames[u].topRows(n).colwise().sum().transpose();
    count += n;
  }
  if (count == 0)
    throw Error("closed-mouth base: no training utterance starts with silence, so the closed-mouth "
                "face cannot be found (label a leading silence, or give the base face explicitly)");
  Eigen::VectorXd base = sum / static_cast<double>(count);
  if (!base.allFinite()) throw Error("closed-mouth base: the leading-silence marker frames contain gaps");
  return base;
}

int leading_silence_frames(const std::vector<std::string>& phone_per_frame,
                           const std::vector<std::string>& silence_phones) {
  int n = 0;
  while (n < static_cast<int>(phone_per_frame.size()) &&
         std::find(silence_phones.begin(), silence_phones.end(), phone_per_frame[n]) != silence_phones.end())
    ++n;
  return n;
}

}  // namespace speechface::face
