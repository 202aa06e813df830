// Head stabilisation: the rigid motion of the head markers is removed from every frame
// before anything else sees the face markers (METHOD.md: the face is measured in the
// head's own frame).
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "markers/markers.h"

namespace speechface::markers {

// The rigid transform (rotation + translation, no scale) that best maps `from` onto
// `to` in the least-squares sense (Kabsch). Needs 3 or more non-collinear points.
Eigen::Isometry3d kabsch(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

// Aligns each frame's head markers onto their mean pose and applies that transform to
// every marker of the frame. The mean pose is refined (generalised Procrustes): the mean
// of the frames with every head marker seen, then the mean of those frames aligned onto
// it. A frame with 3 or more head markers seen is aligned on those; a frame with fewer
// cannot be stabilised and all its markers become gaps. Throws Error when a head marker
// is missing from `data`, fewer than 3 are named, or no frame sees them all.
void remove_head_motion(MarkerData& data, const std::vector<std::string>& head_markers);

}  // namespace speechface::markers
