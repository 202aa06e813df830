// `speechface rig build`: the paper's section 3 made automatic. From a PCA face model and
// a head mesh whose markers are bound to its surface, build the difference shapes PCA'q+
// and PCA'q- as sparse deltas on the cage, and the jaw (axis, per-component angle, rigid
// lower teeth and tongue).
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "face/pca.h"
#include "head/followers.h"
#include "head/mesh.h"
#include "head/rig_file.h"

namespace speechface::rig {

struct BoundMarker {
  std::string name;
  Eigen::Vector3f position;  // on the mesh surface, mesh units
  int face = -1;             // the cage face it lies on (-1: nearest skin vertices); where
                             // the lips touch, only the face tells upper from lower
};

struct RigBuildOptions {
  // Each marker moves a cluster of skin vertices with weights that fall off with the
  // geodesic (along-the-surface) distance, Gaussian with this sigma (mesh units, mm):
  // the lower lip is far from the upper lip along the surface even where they touch.
  float cluster_sigma = 14.0f;
  // Beyond this many sigmas a marker moves nothing (keeps the deltas sparse).
  float cluster_cutoff = 3.0f;
  // Laplacian smoothing passes over the lip region (the paper smoothed it by hand).
  int lip_smoothing_passes = 2;
  // "mouth": the oral cavity joined to the lips (rig/makehuman_head.h) moves with them; its
  // roof, "palate", is refined with it (parts meet without cracks only at one level).
  std::vector<std::string> skin_groups = {"skin", "mouth", "palate"};
  std::vector<std::string> jaw_rigid_groups = {"teeth_lower", "gums_lower", "tongue"};
  // Vertices that follow the skin (head/followers.h): every difference shape moves them too.
  std::vector<head::Follower> followers;
  // Markers that ride on the jaw: their motion against the head gives the jaw's axis.
  std::vector<std::string> jaw_markers = {"lip_lower", "lip_lower_side"};
  // Mirror the half-face markers to the other side (x -> -x); those within this
  // distance of the mid-plane are on it and are not mirrored.
  bool mirror = true;
  float midline = 3.0f;
};

// A rigid motion fitted to two point sets: after ~= R (before - pivot) + pivot + slide * axis.
struct RotationFit {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // the point of the axis nearest the points' centroid
  double angle = 0.0;                                // radians, right-handed about axis
  double rms = 0.0;                                  // residual of the rigid fit
};
// Kabsch fit, then the screw axis of the rotation. Needs >= 3 non-collinear points.
RotationFit fit_rotation(const Eigen::Matrix3Xd& before, const Eigen::Matrix3Xd& after);

struct RigBuildReport {
  double scale = 1.0;           // model units -> mesh units
  double alignment_rms = 0.0;   // of the model's base markers against the bound ones (mesh units)
  std::vector<double> jaw_degrees;  // per component at weight_max
  int moved_vertices = 0;
};

// The lips' region on a cage with a "mouth" group (the lining the skin folds into at the
// lips, as MakeHuman's head has): skin vertices within the vermilion's height of the line
// where skin meets lining, the height tapering to the corners; empty without such a group.
head::Region lip_region(const head::Mesh& cage);

// Throws Error when a model marker is not bound, or the bound markers cannot fix the
// model-to-mesh alignment.
head::Rig build_rig(const head::Mesh& cage, const std::vector<BoundMarker>& markers, const face::PcaFaceBasis& model,
              const RigBuildOptions& options, RigBuildReport* report = nullptr);

}  // namespace speechface::rig
