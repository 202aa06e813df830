// PCA on real face geometry: MakeHuman's base head and three of its mouth targets (artist-
// made displacements, CC0) drive a "recording" of mouth vertices used as markers.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "face/pca.h"
#include "testing.h"

namespace speechface::face {
namespace {

std::vector<Eigen::Vector3d> read_obj_vertices(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector3d> v;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::istringstream s(line.substr(2));
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    }
  return v;
}

std::map<int, Eigen::Vector3d> read_target(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::map<int, Eigen::Vector3d> d;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    int index = 0;
    Eigen::Vector3d p;
    if (s >> index >> p.x() >> p.y() >> p.z()) d[index] = p;
  }
  return d;
}

TEST(PcaRealData, MakeHumanMouthTargetsAreRecoveredAroundTheClosedMouth) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const std::filesystem::path mh = data / "makehuman";
  const std::vector<Eigen::Vector3d> base_mesh = read_obj_vertices(mh / "base.obj");
  ASSERT_EQ(base_mesh.size(), 19158u);
  const char* names[] = {"mouth-open", "mouth-pursing", "mouth-retraction"};
  std::vector<std::map<int, Eigen::Vector3d>> targets;
  for (const char* n : names) targets.push_back(read_target(mh / "targets" / (std::string(n) + ".target")));
  for (const auto& t : targets) ASSERT_GT(t.size(), 100u);

  // Markers: the 14 vertices mouth-open moves most (the lips and chin), in mm (OBJ: dm).
  std::vector<std::pair<double, int>> moved;
  for (const auto& [index, d] : targets[0]) moved.push_back({-d.norm(), index});
  std::sort(moved.begin(), moved.end());
  const int n = 14;
  Eigen::VectorXd closed(3 * n);
  Eigen::MatrixXd shapes = Eigen::MatrixXd::Zero(3 * n, 3);  // target displacements at the markers
  for (int m = 0; m < n; ++m) {
    const int v = moved[static_cast<std::size_t>(m)].second;
    closed.segment<3>(3 * m) = 100.0 * base_mesh[static_cast<std::size_t>(v)];
    for (int t = 0; t < 3; ++t) {
      const auto it = targets[static_cast<std::size_t>(t)].find(v);
      if (it != targets[static_cast<std::size_t>(t)].end()) shapes.block<3, 1>(3 * m, t) = 100.0 * it->second;
    }
  }

  // A recording: closed mouth first, then smooth one-sided mixtures of the three shapes.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> phase(0, 6.28);
  const double p[3] = {phase(rng), phase(rng), phase(rng)};
  const int frames = 1000;
  Eigen::MatrixXd rec(frames, 3 * n);
  for (int f = 0; f < frames; ++f) {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (f >= 50)
      for (int t = 0; t < 3; ++t) w(t) = (0.5 + 0.5 * std::sin(0.05 * (t + 1) * f + p[t])) * (t == 0 ? 1.0 : 0.6);
    rec.row(f) = (closed + shapes * w).transpose();
  }
  const Eigen::VectorXd base = closed_mouth_base({rec}, {50});
  EXPECT_LT((base - closed).cwiseAbs().maxCoeff(), 1e-9);

  PcaOptions options;
  options.min_contribution = 0.999999;
  const PcaFaceBasis model = fit_pca(rec, base, options);
  EXPECT_EQ(model.num_components(), 3) << "three targets, three components";
  EXPECT_LT((model.reconstruct_frames(model.project_frames(rec)) - rec).cwiseAbs().maxCoeff(), 1e-6);
  // The components span exactly the targets' displacements.
  const Eigen::MatrixXd residual = shapes - model.components * (model.components.transpose() * shapes);
  EXPECT_LT(residual.norm() / shapes.norm(), 1e-9);
  EXPECT_GT(model.weight_max(0), 0);
  EXPECT_GT(model.project_frames(rec).col(0).mean(), 0) << "opening the mouth raises PCA1";
}

}  // namespace
}  // namespace speechface::face
