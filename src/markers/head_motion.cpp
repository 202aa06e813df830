#include "markers/head_motion.h"

#include <Eigen/SVD>

#include "core/error.h"

namespace speechface::markers {

Eigen::Isometry3d kabsch(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size() || from.size() < 3)
    throw Error("kabsch: expected two equally long point lists of 3 or more points");
  Eigen::Vector3d from_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_centre = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    from_centre += from[i];
    to_centre += to[i];
  }
  from_centre /= static_cast<double>(from.size());
  to_centre /= static_cast<double>(to.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i)
    covariance += (from[i] - from_centre) * (to[i] - to_centre).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A reflection fits mirrored point sets better; a head cannot mirror, so flip the
  // axis of the smallest singular value instead.
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) correction(2, 2) = -1;
  const Eigen::Matrix3d rotation = svd.matrixV() * correction * svd.matrixU().transpose();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = to_centre - rotation * from_centre;
  return transform;
}

namespace {

struct HeadPoints {
  std::vector<Eigen::Vector3d> seen;
  std::vector<Eigen::Vector3d> reference;  // the matching points of the mean pose
};

HeadPoints head_points(const MarkerData& data, int frame, const std::vector<int>& head,
                       const std::vector<Eigen::Vector3d>& mean_pose) {
  HeadPoints points;
  for (size_t i = 0; i < head.size(); ++i)
    if (data.valid(frame, head[i])) {
      points.seen.push_back(data.at(frame, head[i]));
      points.reference.push_back(mean_pose[i]);
    }
  return points;
}

}  // namespace

void remove_head_motion(MarkerData& data, const std::vector<std::string>& head_markers) {
  if (head_markers.size() < 3)
    throw Error("head stabilisation needs 3 or more head markers, " + std::to_string(head_markers.size()) + " given");
  std::vector<int> head;
  for (const std::string& name : head_markers) {
    const int index = data.marker_index(name);
    if (index < 0) throw Error("head marker '" + name + "' is not among the recorded markers");
    head.push_back(index);
  }
  std::vector<int> complete_frames;
  for (int f = 0; f < data.frames; ++f) {
    bool all = true;
    for (int index : head) all = all && data.valid(f, index);
    if (all) complete_frames.push_back(f);
  }
  if (complete_frames.empty()) throw Error("no frame sees every head marker: cannot find the mean head pose");

  const auto mean_of = [&](const std::vector<Eigen::Isometry3d>* align) {
    std::vector<Eigen::Vector3d> mean(head.size(), Eigen::Vector3d::Zero());
    for (size_t k = 0; k < complete_frames.size(); ++k)
      for (size_t i = 0; i < head.size(); ++i) {
        const Eigen::Vector3d& p = data.at(complete_frames[k], head[i]);
        mean[i] += align ? Eigen::Vector3d((*align)[k] * p) : p;
      }
    for (Eigen::Vector3d& p : mean) p /= static_cast<double>(complete_frames.size());
    return mean;
  };
  // Averaging unaligned poses blurs the shape when the head turns; averaging the poses
  // aligned onto that first mean gives a rigid-looking reference (two rounds suffice for
  // the small motions of a seated speaker).
  std::vector<Eigen::Vector3d> mean_pose = mean_of(nullptr);
  for (int round = 0; round < 2; ++round) {
    std::vector<Eigen::Isometry3d> align;
    for (int f : complete_frames) {
      const HeadPoints points = head_points(data, f, head, mean_pose);
      align.push_back(kabsch(points.seen, points.reference));
    }
    mean_pose = mean_of(&align);
  }

  for (int f = 0; f < data.frames; ++f) {
    const HeadPoints points = head_points(data, f, head, mean_pose);
    if (points.seen.size() < 3) {
      for (int m = 0; m < data.marker_count(); ++m) data.at(f, m) = gap_position();
      continue;
    }
    const Eigen::Isometry3d transform = kabsch(points.seen, points.reference);
    for (int m = 0; m < data.marker_count(); ++m)
      if (data.valid(f, m)) data.at(f, m) = transform * data.at(f, m);
  }
}

}  // namespace speechface::markers
