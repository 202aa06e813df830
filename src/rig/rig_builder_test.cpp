#include "rig/rig_builder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/error.h"

namespace speechface::rig {

namespace {

// A 200 x 160 mm sheet of quads (10 mm) with a 100 mm slit along y = 0 -- a mouth whose
// lips touch: the rows above and below the slit use separate vertices there.
struct Sheet {
  head::Mesh mesh;
  std::map<std::pair<int, int>, int> upper, lower;  // grid (i, j) -> vertex; lower differs on the slit
  int face_above(int i) const { return face_of.at({i, 0}); }
  int face_below(int i) const { return face_of.at({i, -1}); }
  std::map<std::pair<int, int>, int> face_of;       // (i, j) of the face's lower-left corner
};

Sheet make_sheet() {
  Sheet s;
  for (int j = -8; j <= 8; ++j)
    for (int i = -10; i <= 10; ++i) {
      const int v = static_cast<int>(s.mesh.positions.size());
      s.mesh.positions.emplace_back(10.0f * static_cast<float>(i), 10.0f * static_cast<float>(j), 0.0f);
      s.upper[{i, j}] = s.lower[{i, j}] = v;
    }
  for (int i = -4; i <= 4; ++i) {  // the slit: a second vertex for the lower lip
    s.lower[{i, 0}] = static_cast<int>(s.mesh.positions.size());
    s.mesh.positions.emplace_back(10.0f * static_cast<float>(i), 0.0f, 0.0f);
  }
  s.mesh.groups = {"skin"};
  for (int j = -8; j < 8; ++j)
    for (int i = -10; i < 10; ++i) {
      // The row just below the slit (j = -1) ends on the lower copies; every other row
      // uses the upper ones.
      const auto& top = j == -1 ? s.lower : s.upper;
      const int a = s.upper.at({i, j}), b = s.upper.at({i + 1, j});
      const int c = top.at({i + 1, j + 1}), d = top.at({i, j + 1});
      s.face_of[{i, j}] = s.mesh.face_count();
      s.mesh.face_sizes.push_back(4);
      for (int v : {a, b, c, d}) s.mesh.face_vertices.push_back(v);
      s.mesh.face_group.push_back(0);
    }
  return s;
}

// A face model in its own frame (rotated, scaled, shifted from the mesh's), with two
// components: 1 opens the lips (upper up, lower down), 2 spreads the corner.
face::PcaFaceBasis sheet_model(const std::vector<Eigen::Vector3d>& mesh_points, const Eigen::Matrix3d& rot,
                            double scale, const Eigen::Vector3d& shift) {
  face::PcaFaceBasis m;
  const int n = static_cast<int>(mesh_points.size());
  m.marker_names = {"lip_upper", "lip_lower", "lip_corner", "cheek_1"};
  m.base.resize(3 * n);
  for (int i = 0; i < n; ++i) m.base.segment<3>(3 * i) = rot.transpose() * (mesh_points[i] - shift) / scale;
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(3 * n, 2);
  Eigen::Vector3d up = rot.transpose() * Eigen::Vector3d::UnitY(), side = rot.transpose() * Eigen::Vector3d::UnitX();
  u.block<3, 1>(0, 0) = up;
  u.block<3, 1>(3, 0) = -up;
  u.block<3, 1>(6, 1) = side;
  u.block<3, 1>(9, 1) = 0.3 * side;
  m.components = u;
  m.components.col(0).normalize();
  m.components.col(1).normalize();
  m.weight_min = Eigen::Vector2d(-1.0, -4.0);
  m.weight_max = Eigen::Vector2d(8.0, 4.0);
  m.eigenvalues = Eigen::VectorXd::Ones(3 * n);
  return m;
}

}  // namespace

TEST(FitRotation, RecoversAKnownAxisAngleAndPivot) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.9, 0.1, -0.2).normalized();
  const Eigen::Vector3d pivot(5.0, -40.0, 12.0);
  const double angle = 12.0 * M_PI / 180.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  Eigen::Matrix3Xd before(3, 6), after(3, 6);
  const Eigen::AngleAxisd r(angle, axis);
  for (int i = 0; i < 6; ++i) {
    before.col(i) = Eigen::Vector3d(u(rng), u(rng) - 60.0, u(rng) + 80.0);
    after.col(i) = r * (before.col(i) - pivot) + pivot;
  }
  const RotationFit fit = fit_rotation(before, after);
  const double axis_error = std::acos(std::min(1.0, std::abs(fit.axis.dot(axis)))) * 180.0 / M_PI;
  EXPECT_LT(axis_error, 1.0);
  EXPECT_NEAR(std::abs(fit.angle) * 180.0 / M_PI, 12.0, 1.0);
  // The recovered pivot lies on the true axis (within 1 mm).
  const Eigen::Vector3d off = fit.pivot - pivot;
  EXPECT_LT((off - off.dot(axis) * axis).norm(), 1.0);
  EXPECT_LT(fit.rms, 1e-6);
}

TEST(BuildRig, MarkersFollowThePcaModelAndTheLipsStayApart) {
  const Sheet sheet = make_sheet();
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {0, 0, 0}, {60, 0, 0}, {50, 50, 0}};
  const std::vector<BoundMarker> markers = {{"lip_upper", {0, 0, 0}, sheet.face_above(0)},
                                            {"lip_lower", {0, 0, 0}, sheet.face_below(0)},
                                            {"lip_corner", {60, 0, 0}, -1},
                                            {"cheek_1", {50, 50, 0}, -1}};
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  const face::PcaFaceBasis model = sheet_model(points, rot, 0.5, Eigen::Vector3d(3, -7, 20));
  RigBuildOptions options;
  options.mirror = false;
  options.lip_smoothing_passes = 0;
  RigBuildReport report;
  const head::Rig rig = build_rig(sheet.mesh, markers, model, options, &report);
  EXPECT_NEAR(report.scale, 0.5, 1e-6);  // model coordinates are twice the mesh's
  EXPECT_LT(report.alignment_rms, 1e-6);

  auto deformed = [&](const Eigen::Vector2d& w, int v) {
    Eigen::Vector3f p = sheet.mesh.positions[static_cast<size_t>(v)];
    for (const head::Target& t : rig.targets) {
      const double wq = w[t.component];
      const double share = t.positive ? (wq > 0 ? wq / model.weight_max[t.component] : 0.0)
                                      : (wq < 0 ? wq / model.weight_min[t.component] : 0.0);
      for (size_t k = 0; k < t.vertices.size(); ++k)
        if (t.vertices[k] == v) p += static_cast<float>(share) * t.deltas[k];
    }
    return p;
  };
  const int marker_vertex[4] = {sheet.upper.at({0, 0}), sheet.lower.at({0, 0}), sheet.upper.at({6, 0}),
                                sheet.upper.at({5, 5})};
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_real_distribution<double> w0(-1.0, 8.0), w1(-4.0, 4.0);
    const Eigen::Vector2d w(w0(rng), w1(rng));
    const Eigen::VectorXd face = model.reconstruct(w);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d expected = 0.5 * (rot * face.segment<3>(3 * i)) + Eigen::Vector3d(3, -7, 20);
      const Eigen::Vector3f got = deformed(w, marker_vertex[i]);
      EXPECT_LT((got.cast<double>() - expected).norm(), 0.5) << "marker " << model.marker_names[i] << " trial " << trial;
    }
  }
  // Opening: just below the slit the skin goes down with the lower lip, just above it up.
  const Eigen::Vector2d open(8.0, 0.0);
  EXPECT_LT(deformed(open, sheet.lower.at({1, 0})).y(), -1.0f);
  EXPECT_GT(deformed(open, sheet.upper.at({1, 0})).y(), 1.0f);
  EXPECT_LT(deformed(open, sheet.upper.at({1, -1})).y(), -10.0f + 0.5f) << "the lower lip was dragged up";
  // Far from every marker nothing moves.
  EXPECT_LT((deformed(open, sheet.upper.at({-10, 8})) - sheet.mesh.positions[static_cast<size_t>(sheet.upper.at({-10, 8}))]).norm(), 1e-3f);
}

// Issue 32: a marker's mirror image enters the surface through the mirror of its face, not
// through the vertices nearest it, which where the lips touch are the upper and the lower
// lip's alike: the mouth then opens as much on the right as on the left.
TEST(BuildRig, TheMirroredHalfMovesAsTheBoundHalfDoes) {
  const Sheet sheet = make_sheet();
  const std::vector<Eigen::Vector3d> points = {{30, 0, 0}, {30, 0, 0}, {60, 0, 0}, {50, 50, 0}};
  const std::vector<BoundMarker> markers = {{"lip_upper", {30, 0, 0}, sheet.face_above(3)},
                                            {"lip_lower", {30, 0, 0}, sheet.face_below(3)},
                                            {"lip_corner", {60, 0, 0}, -1},
                                            {"cheek_1", {50, 50, 0}, -1}};
  const face::PcaFaceBasis model = sheet_model(points, Eigen::Matrix3d::Identity(), 1.0, Eigen::Vector3d::Zero());
  RigBuildOptions options;
  options.lip_smoothing_passes = 0;
  const head::Rig rig = build_rig(sheet.mesh, markers, model, options);
  auto moved = [&](int v) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    for (const head::Target& t : rig.targets)
      if (t.component == 0 && t.positive)
        for (size_t k = 0; k < t.vertices.size(); ++k)
          if (t.vertices[k] == v) d += t.deltas[k];
    return d;
  };
  for (int i : {1, 2, 3, 4})
    for (const auto* lip : {&sheet.upper, &sheet.lower}) {
      const Eigen::Vector3f left = moved(lip->at({i, 0})), right = moved(lip->at({-i, 0}));
      EXPECT_GT(std::abs(left.y()), 0.3f) << "the mouth opens at x = " << 10 * i;
      EXPECT_NEAR(right.y(), left.y(), 0.02f * std::abs(left.y()))
          << (lip == &sheet.upper ? "upper" : "lower") << " lip at x = +-" << 10 * i;
      EXPECT_NEAR(right.x(), -left.x(), 0.02f * std::abs(left.y()));
    }
}

TEST(BuildRig, AnUnboundModelMarkerIsAnError) {
  const Sheet sheet = make_sheet();
  const face::PcaFaceBasis model = sheet_model({{0, 0, 0}, {0, 0, 0}, {60, 0, 0}, {50, 50, 0}}, Eigen::Matrix3d::Identity(),
                                            1.0, Eigen::Vector3d::Zero());
  try {
    build_rig(sheet.mesh, {{"lip_upper", {0, 0, 0}, -1}}, model, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lip_lower"), std::string::npos) << e.what();
  }
}

}  // namespace speechface::rig
