#include "head/subdiv.h"
#include "head/test_meshes.h"

#include <gtest/gtest.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "core/error.h"
#include "testing.h"

namespace speechface::head {
namespace {

using head::Mesh;

using test_meshes::cube;

// Every cube face its own UV island: face f maps to the square [f, f+1] x [0, 1].
Mesh cube_with_island_uvs() {
  Mesh m = cube();
  const float corner_u[4] = {0, 1, 1, 0}, corner_v[4] = {0, 0, 1, 1};
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 4; ++c) {
      m.face_uvs.push_back(static_cast<int>(m.uvs.size()));
      m.uvs.emplace_back(static_cast<float>(f) + corner_u[c], corner_v[c]);
    }
  return m;
}

// An open n x n grid of quads on z = bump(x, y), UVs an affine map of (x, y).
Mesh grid(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = static_cast<float>(i), y = static_cast<float>(j);
      m.positions.emplace_back(x, y, 0.3f * std::sin(x) * std::cos(y));
      m.uvs.emplace_back(0.25f * x + 0.1f, 0.2f * y - 0.05f * x);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.face_vertices.insert(m.face_vertices.end(), {a, a + 1, a + n + 2, a + n + 1});
      m.face_sizes.push_back(4);
      m.face_group.push_back(0);
    }
  m.face_uvs = m.face_vertices;
  m.groups = {"grid"};
  return m;
}

std::vector<Eigen::Vector3f> refined_positions(const Refined& r,
                                               const std::vector<Eigen::Vector3f>& control) {
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(r.refined_vertices));
  apply_stencils_cpu(r, control, out);
  return out;
}

// Catmull-Clark on a closed all-quad mesh: V' = V + E + F, E' = 2E + 4F, F' = 4F.
TEST(Refine, CubeCountsFollowTheRefinementRecurrence) {
  long vertices = 8, edges = 12, faces = 6;
  for (int level = 0; level <= kMaxSubdivLevel; ++level) {
    const Refined r = refine(cube(), level);
    EXPECT_EQ(r.control_vertices, 8);
    EXPECT_EQ(r.refined_vertices, vertices) << "level " << level;
    EXPECT_EQ(static_cast<long>(r.triangles.size()), 3 * 2 * faces) << "level " << level;
    EXPECT_EQ(r.stencil_offsets.size(), static_cast<std::size_t>(r.refined_vertices) + 1);
    EXPECT_EQ(r.stencil_offsets.back(), r.stencil_indices.size());
    EXPECT_EQ(r.stencil_indices.size(), r.stencil_weights.size());
    for (const auto v : r.triangles) EXPECT_LT(v, static_cast<std::uint32_t>(r.refined_vertices));
    for (const auto s : r.stencil_indices) EXPECT_LT(s, 8u);
    if (level == 1) {
      EXPECT_EQ(r.refined_vertices, 26);
    }
    const long next_vertices = vertices + edges + faces;
    edges = 2 * edges + 4 * faces;
    faces *= 4;
    vertices = next_vertices;
  }
}

TEST(Refine, LevelZeroIsTheIdentity) {
  const Mesh c = cube();
  const Refined r = refine(c, 0);
  ASSERT_EQ(r.refined_vertices, 8);
  for (std::uint32_t v = 0; v < 8; ++v) {
    ASSERT_EQ(r.stencil_offsets[v + 1] - r.stencil_offsets[v], 1u);
    EXPECT_EQ(r.stencil_indices[r.stencil_offsets[v]], v);
    EXPECT_EQ(r.stencil_weights[r.stencil_offsets[v]], 1.f);
  }
  EXPECT_EQ(refined_positions(r, c.positions), c.positions);
  // Quads fanned into two triangles from the first corner: (0 2 3) (0 3 1) for face 0.
  EXPECT_EQ(std::vector<std::uint32_t>(r.triangles.begin(), r.triangles.begin() + 6),
            (std::vector<std::uint32_t>{0, 2, 3, 0, 3, 1}));
}

TEST(Refine, CsrStencilsAppliedByHandMatchOpenSubdiv) {
  Mesh c = cube();
  std::mt19937 random(7);
  std::uniform_real_distribution<float> jitter(-0.3f, 0.3f);
  for (auto& p : c.positions) p += Eigen::Vector3f(jitter(random), jitter(random), jitter(random));
  for (int level = 0; level <= 3; ++level) {
    const Refined r = refine(c, level);
    const std::vector<Eigen::Vector3f> reference = refined_positions(r, c.positions);
    for (int v = 0; v < r.refined_vertices; ++v) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float weights = 0;
      for (auto k = r.stencil_offsets[static_cast<std::size_t>(v)];
           k < r.stencil_offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        sum += r.stencil_weights[k] * c.positions[r.stencil_indices[k]];
        weights += r.stencil_weights[k];
      }
      EXPECT_NEAR(weights, 1.f, 1e-5f) << "stencils are affine";
      EXPECT_LE((sum - reference[static_cast<std::size_t>(v)]).norm(),
                1e-6f * (1 + reference[static_cast<std::size_t>(v)].norm()))
          << "level " << level << " vertex " << v;
    }
  }
}

// Positions refined one level at a time with Far::PrimvarRefiner, an independent path
// through OpenSubdiv that builds no stencils.
struct Point {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  void Clear() { p.setZero(); }
  void AddWithWeight(const Point& src, float weight) { p += weight * src.p; }
};
std::vector<Eigen::Vector3f> refine_level_by_level(const Mesh& cage, int level,
                                                   const SubdivOptions& options) {
  namespace Far = OpenSubdiv::Far;
  namespace Sdc = OpenSubdiv::Sdc;
  std::vector<int> pairs;
  std::vector<float> weights;
  for (const Crease& c : options.creases) {
    pairs.insert(pairs.end(), {c.v0, c.v1});
    weights.push_back(c.sharpness);
  }
  Far::TopologyDescriptor d;
  d.numVertices = cage.vertex_count();
  d.numFaces = cage.face_count();
  d.numVertsPerFace = cage.face_sizes.data();
  d.vertIndicesPerFace = cage.face_vertices.data();
  d.numCreases = static_cast<int>(weights.size());
  d.creaseVertexIndexPairs = pairs.data();
  d.creaseWeights = weights.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(options.boundary == SubdivOptions::Boundary::EdgeOnly
                                      ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                      : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));
  std::vector<Point> points(cage.positions.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i].p = cage.positions[i];
  for (int l = 1; l <= level; ++l) {
    std::vector<Point> finer(static_cast<std::size_t>(refiner->GetLevel(l).GetNumVertices()));
    Point* destination = finer.data();
    Far::PrimvarRefiner(*refiner).Interpolate(l, points.data(), destination);
    points = std::move(finer);
  }
  std::vector<Eigen::Vector3f> out;
  for (const Point& q : points) out.push_back(q.p);
  return out;
}

TEST(Refine, StencilsAgreeWithLevelByLevelRefinementAndHaveNoRepeatedSources) {
  Mesh c = cube();
  std::mt19937 random(11);
  std::uniform_real_distribution<float> jitter(-0.3f, 0.3f);
  for (auto& p : c.positions) p += Eigen::Vector3f(jitter(random), jitter(random), jitter(random));
  SubdivOptions creased;
  creased.creases = {{0, 1, 2.5f}, {1, 3, 10.f}, {4, 6, 0.5f}};
  for (const Mesh& cage : {c, grid(3)})
    for (const SubdivOptions& options : {SubdivOptions{}, creased}) {
      if (cage.vertex_count() != 8 && !options.creases.empty())
        continue;  // creases name cube edges
      const Refined r = refine(cage, 3, options);
      const auto expected = refine_level_by_level(cage, 3, options);
      const auto got = refined_positions(r, cage.positions);
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t v = 0; v < got.size(); ++v)
        EXPECT_LE((got[v] - expected[v]).norm(), 1e-5f) << "vertex " << v;
      for (std::size_t v = 0; v + 1 < r.stencil_offsets.size(); ++v) {
        std::vector<std::uint32_t> sources(r.stencil_indices.begin() + r.stencil_offsets[v],
                                           r.stencil_indices.begin() + r.stencil_offsets[v + 1]);
        std::sort(sources.begin(), sources.end());
        EXPECT_EQ(std::adjacent_find(sources.begin(), sources.end()), sources.end())
            << "stencil " << v;
      }
    }
}

TEST(Refine, CubeConvergesToItsLimitSurface) {
  // Limit of a valence-n vertex of an all-quad mesh: (n^2 v + 4 sum(edge neighbours) +
  // sum(diagonal neighbours)) / (n (n + 5)). Cube corner (1,1,1), n = 3: x = (9 + 4 - 1) / 24
  // = 1/2. Face centre after one step (0,0,1), n = 4, edge neighbours (+-3/4, 0, 3/4) and
  // (0, +-3/4, 3/4), diagonals the corners' vertex points 5/9 (+-1, +-1, 1):
  // z = (16 + 12 + 20/9) / 36 = 68/81.
  const double corner_limit = 0.5, face_limit = 68.0 / 81.0;
  double previous_corner = 1e9, previous_face = 1e9;
  for (int level = 1; level <= kMaxSubdivLevel; ++level) {
    const Mesh c = cube();
    const Refined r = refine(c, level);
    const std::vector<Eigen::Vector3f> p = refined_positions(r, c.positions);
    const auto centre = std::find_if(p.begin(), p.end(), [](const Eigen::Vector3f& q) {
      return std::abs(q.x()) < 1e-6f && std::abs(q.y()) < 1e-6f && q.z() > 0;
    });
    ASSERT_NE(centre, p.end());
    const auto corner = std::max_element(
        p.begin(), p.end(), [](const auto& a, const auto& b) { return a.sum() < b.sum(); });
    EXPECT_FLOAT_EQ(corner->x(), corner->z()) << "symmetry";
    const double face_error = std::abs(centre->z() - face_limit);
    const double corner_error = std::abs(corner->x() - corner_limit);
    EXPECT_LT(face_error, previous_face) << "level " << level;
    EXPECT_LT(corner_error, previous_corner) << "level " << level;
    previous_face = face_error;
    previous_corner = corner_error;
  }
  EXPECT_LT(previous_face, 0.005);
  EXPECT_LT(previous_corner, 0.005);
}

TEST(Refine, TrianglesFaceOutwardAndAdjacencyIsSortedAndComplete) {
  for (int level = 0; level <= 3; ++level) {
    const Mesh c = cube();
    const Refined r = refine(c, level);
    const std::vector<Eigen::Vector3f> p = refined_positions(r, c.positions);
    const std::size_t triangles = r.triangles.size() / 3;
    for (std::size_t t = 0; t < triangles; ++t) {
      const Eigen::Vector3f& a = p[r.triangles[3 * t]];
      const Eigen::Vector3f& b = p[r.triangles[3 * t + 1]];
      const Eigen::Vector3f& d = p[r.triangles[3 * t + 2]];
      EXPECT_GT((b - a).cross(d - a).dot(a + b + d), 0.f) << "level " << level << " triangle " << t;
    }
    ASSERT_EQ(r.vertex_face_offsets.size(), static_cast<std::size_t>(r.refined_vertices) + 1);
    ASSERT_EQ(r.vertex_faces.size(), r.triangles.size());
    for (std::size_t v = 0; v < static_cast<std::size_t>(r.refined_vertices); ++v) {
      std::vector<std::uint32_t> expected;
      for (std::size_t t = 0; t < triangles; ++t)
        if (std::count(r.triangles.begin() + static_cast<long>(3 * t),
                       r.triangles.begin() + static_cast<long>(3 * t + 3), v))
          expected.push_back(static_cast<std::uint32_t>(t));
      const std::vector<std::uint32_t> listed(
          r.vertex_faces.begin() + r.vertex_face_offsets[v],
          r.vertex_faces.begin() + r.vertex_face_offsets[v + 1]);
      EXPECT_EQ(listed, expected) << "level " << level << " vertex " << v;
    }
  }
}

double total_area(const std::vector<std::uint32_t>& triangles, const std::vector<Eigen::Vector3f>& p) {
  double area = 0.0;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3)
    area += 0.5 * (p[triangles[t + 1]] - p[triangles[t]]).cross(p[triangles[t + 2]] - p[triangles[t]]).norm();
  return area;
}

// The shadow map's casters: the level above on the same refined vertices, a quarter of
// the triangles of an all-quad cage, wound the same way and close to the fine surface.
TEST(Refine, CoarseTrianglesAreTheLevelAboveOnTheSameVertices) {
  EXPECT_EQ(refine(cube(), 0).coarse_triangles, refine(cube(), 0).triangles);
  for (const Mesh& c : {cube(), grid(4)}) {
    double previous_ratio = 0.0;
    for (int level = 1; level <= 3; ++level) {
      const Refined r = refine(c, level);
      ASSERT_EQ(r.coarse_triangles.size() * 4, r.triangles.size()) << "level " << level;
      const std::vector<Eigen::Vector3f> p = refined_positions(r, c.positions);
      for (const auto v : r.coarse_triangles) ASSERT_LT(v, static_cast<std::uint32_t>(r.refined_vertices));
      const double fine = total_area(r.triangles, p), coarse = total_area(r.coarse_triangles, p);
      // Chords fall short of the surface by the square of the angle a coarse face spans:
      // the cube's 8-vertex cage is a blob whose level-1 faces span 90 degrees; the
      // grid's gentle bumps lose little at any level.
      EXPECT_LT(coarse, fine) << "level " << level;
      EXPECT_GT(coarse / fine, previous_ratio) << "level " << level;
      previous_ratio = coarse / fine;
      if (c.face_count() != 6) {
        EXPECT_NEAR(coarse / fine, 1.0, 0.03) << "grid, level " << level;
        continue;
      }
      for (std::size_t t = 0; t + 2 < r.coarse_triangles.size(); t += 3) {  // the cube: outward
        const Eigen::Vector3f &a = p[r.coarse_triangles[t]], &b = p[r.coarse_triangles[t + 1]],
                              &d = p[r.coarse_triangles[t + 2]];
        EXPECT_GT((b - a).cross(d - a).dot(a + b + d), 0.f) << "level " << level;
      }
    }
    EXPECT_GT(previous_ratio, 0.97) << "level 3";
  }
}

// Two levels above: a sixteenth of the triangles on the same vertices, and chords further
// from the surface than the level above's (the sags the shadow casters are chosen by).
TEST(Refine, CoarserTrianglesAreTwoLevelsAboveAndFallFurtherFromTheSurface) {
  EXPECT_TRUE(refine(cube(), 1).coarser_triangles.empty());
  EXPECT_EQ(refine(cube(), 0).coarse_sag, 0.0f);
  for (const Mesh& c : {cube(), grid(4)}) {
    for (int level = 2; level <= 3; ++level) {
      const Refined r = refine(c, level);
      ASSERT_EQ(r.coarser_triangles.size() * 16, r.triangles.size()) << "level " << level;
      for (const auto v : r.coarser_triangles) ASSERT_LT(v, static_cast<std::uint32_t>(r.refined_vertices));
      EXPECT_GT(r.coarse_sag, 0.0f) << "level " << level;
      EXPECT_GT(r.coarser_sag, 2.0f * r.coarse_sag) << "level " << level;
    }
    // The cube's cage is a blob: its faces' centres sink far into it (the limit surface of
    // a 2-wide cube is a rounded box about 1.6 wide).
    if (c.face_count() == 6) {
      EXPECT_GT(refine(c, 2).coarser_sag, 0.1f);
    }
  }
  Mesh flat = grid(4);
  for (Eigen::Vector3f& p : flat.positions) p.z() = 0.0f;
  EXPECT_NEAR(refine(flat, 2).coarser_sag, 0.0f, 1e-6f);
}

TEST(Normals, GatherPointsOutwardAndIsFlatOnAPlane) {
  const Mesh c = cube();
  const Refined r = refine(c, 3);
  const auto p = refined_positions(r, c.positions);
  std::vector<Eigen::Vector3f> n(p.size());
  gather_normals_cpu(r, p, n);
  for (std::size_t v = 0; v < p.size(); ++v) {
    EXPECT_NEAR(n[v].norm(), 1.f, 1e-5f);
    EXPECT_GT(n[v].dot(p[v].normalized()), 0.5f) << "vertex " << v;
  }
  // On the cube's symmetry axes the normal is the axis itself.
  for (std::size_t v = 0; v < p.size(); ++v)
    if (std::abs(p[v].x()) < 1e-6f && std::abs(p[v].y()) < 1e-6f) {
      EXPECT_NEAR(std::abs(n[v].z()), 1.f, 1e-6f);
    }

  Mesh plane = grid(2);
  for (auto& q : plane.positions) q.z() = 0;
  const Refined flat = refine(plane, 2);
  const auto fp = refined_positions(flat, plane.positions);
  std::vector<Eigen::Vector3f> fn(fp.size());
  gather_normals_cpu(flat, fp, fn);
  for (const auto& normal : fn)
    EXPECT_EQ(normal, Eigen::Vector3f(0, 0, 1)) << "counter-clockwise in xy";
  std::vector<Eigen::Vector3f> wrong(3);
  EXPECT_NE(testing::error_message([&] { gather_normals_cpu(flat, fp, wrong); }).find("expected"),
            std::string::npos);
}

TEST(Refine, UvsFollowAnAffineMapOfTheSurface) {
  // With pinned corners on both, UVs refine with the same weights as positions, and the
  // stencils are affine: refined UVs must equal the cage's affine map of refined (x, y).
  const Mesh g = grid(3);
  SubdivOptions options;
  options.boundary = SubdivOptions::Boundary::EdgeAndCorner;
  const Refined r = refine(g, 2, options);
  const std::vector<Eigen::Vector3f> p = refined_positions(r, g.positions);
  ASSERT_EQ(r.triangle_uv_indices.size(), r.triangles.size());
  for (std::size_t c = 0; c < r.triangles.size(); ++c) {
    const Eigen::Vector3f& q = p[r.triangles[c]];
    const Eigen::Vector2f expected(0.25f * q.x() + 0.1f, 0.2f * q.y() - 0.05f * q.x());
    EXPECT_LE((r.uvs[r.triangle_uv_indices[c]] - expected).norm(), 1e-5f) << "corner " << c;
  }
}

TEST(Refine, UvSeamsStayInsideTheirIslands) {
  const Mesh c = cube_with_island_uvs();
  SubdivOptions options;
  options.uv_interpolation = SubdivOptions::UvInterpolation::Linear;
  for (int level = 1; level <= 2; ++level) {
    const Refined r = refine(c, level);  // default smoothing first
    const Refined linear = refine(c, level, options);
    const int side = (1 << level) + 1;  // UV values per island side
    EXPECT_EQ(linear.uvs.size(), static_cast<std::size_t>(6 * side * side));
    EXPECT_EQ(r.uvs.size(), linear.uvs.size());
    for (const Refined* refined : {&r, &linear})
      for (std::size_t corner = 0; corner < refined->triangles.size(); ++corner) {
        const float island = static_cast<float>(refined->triangle_cage_face[corner / 3]);
        const Eigen::Vector2f uv = refined->uvs[refined->triangle_uv_indices[corner]];
        EXPECT_GE(uv.x(), island - 1e-6f);
        EXPECT_LE(uv.x(), island + 1 + 1e-6f);
        EXPECT_GE(uv.y(), -1e-6f);
        EXPECT_LE(uv.y(), 1 + 1e-6f);
      }
    // Bilinear: UVs form the regular (side x side) lattice of each island.
    for (const Eigen::Vector2f& uv : linear.uvs) {
      const float steps = static_cast<float>(side - 1);
      EXPECT_NEAR(uv.x() * steps, std::round(uv.x() * steps), 1e-4f);
      EXPECT_NEAR(uv.y() * steps, std::round(uv.y() * steps), 1e-4f);
    }
  }
}

TEST(Refine, SharpCreasesOnEveryEdgeKeepTheCube) {
  SubdivOptions options;
  const Mesh c = cube();
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, 1},
                                                             {2, 3},
                                                             {4, 5},
                                                             {6, 7},
                                                             {0, 2},
                                                             {1, 3},
                                                             {4, 6},
                                                             {5, 7},
                                                             {0, 4},
                                                             {1, 5},
                                                             {2, 6},
                                                             {3, 7}})
    options.creases.push_back({a, b, 10.f});
  const Refined sharp = refine(c, 3, options);
  for (const Eigen::Vector3f& q : refined_positions(sharp, c.positions))
    EXPECT_NEAR(q.cwiseAbs().maxCoeff(), 1.f, 1e-6f) << q.transpose();
  const Refined smooth = refine(c, 3);
  float smallest = 1;
  for (const Eigen::Vector3f& q : refined_positions(smooth, c.positions))
    smallest = std::min(smallest, q.cwiseAbs().maxCoeff());
  EXPECT_LT(smallest, 0.9f) << "without creases the cube rounds off";
}

TEST(Refine, BoundaryModeDecidesWhetherOpenCornersArePinned) {
  const Mesh g = grid(2);
  SubdivOptions options;
  options.boundary = SubdivOptions::Boundary::EdgeAndCorner;
  const auto has_origin = [&](const Refined& r) {
    const auto p = refined_positions(r, g.positions);
    return std::any_of(p.begin(), p.end(),
                       [](const Eigen::Vector3f& q) { return q.norm() == 0.f; });
  };
  EXPECT_TRUE(has_origin(refine(g, 2, options)));
  EXPECT_FALSE(has_origin(refine(g, 2)));  // EdgeOnly smooths the corner away
}

TEST(Refine, RefusesBadInputClearly) {
  EXPECT_NE(testing::error_message([] { refine(cube(), 5); }).find("level 5 is outside 0..4"), std::string::npos);
  Mesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.face_vertices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  fin.face_sizes = {3, 3, 3};
  fin.face_group = {0, 0, 0};
  fin.groups = {"fin"};
  EXPECT_NE(testing::error_message([&] { refine(fin, 1); }).find("1 non-manifold edges"), std::string::npos);
  Mesh extra = cube();
  extra.positions.emplace_back(9.f, 9.f, 9.f);
  EXPECT_NE(testing::error_message([&] { refine(extra, 1); }).find("1 vertices belong to no face"),
            std::string::npos);
  SubdivOptions options;
  options.creases.push_back({0, 7, 2.f});
  EXPECT_NE(testing::error_message([&] { refine(cube(), 1, options); }).find("crease 0 (0-7) is not an edge"),
            std::string::npos);
  const Refined r = refine(cube(), 1);
  std::vector<Eigen::Vector3f> too_few(3), out(26);
  EXPECT_NE(testing::error_message([&] { apply_stencils_cpu(r, too_few, out); }).find("expected 8 and 26"),
            std::string::npos);
}

TEST(Refine, MakeHumanHeadTeethAndTongueAtLevelTwo) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const Mesh base = head::read_obj(data / "makehuman" / "base.obj");
  const std::vector<std::string> body = {"body"};
  const head::Extracted head =
      head::extract_groups(base, body, [](const Eigen::Vector3f& p) { return p.y() > 6.0f; });
  std::vector<head::Extracted> parts = {head};
  for (const char* name : {"helper-upper-teeth", "helper-lower-teeth", "helper-tongue"}) {
    const std::vector<std::string> group = {name};
    parts.push_back(head::extract_groups(base, group));
  }
  for (const head::Extracted& part : parts) {
    const Mesh& cage = part.mesh;
    const Refined r = refine(cage, 2);
    EXPECT_EQ(r.triangles.size(), static_cast<std::size_t>(3 * 2 * 16 * cage.face_count()))
        << cage.groups[0];
    EXPECT_GT(r.refined_vertices, 10 * cage.vertex_count() / 2);
    EXPECT_EQ(r.triangle_uv_indices.size(), r.triangles.size());
    const auto p = refined_positions(r, cage.positions);
    Eigen::AlignedBox3f cage_box, refined_box;
    for (const auto& q : cage.positions) cage_box.extend(q);
    for (const auto& q : p) refined_box.extend(q);
    EXPECT_TRUE(cage_box.contains(refined_box)) << "subdivision stays in the cage's hull";
    for (const auto& uv : r.uvs) EXPECT_TRUE(uv.allFinite());
  }
}

}  // namespace
}  // namespace speechface::head

namespace speechface::head {
namespace {

// The separate, higher-resolution MakeHuman teeth and tongue meshes (no `g` records).
TEST(Refine, MakeHumanSeparateTeethAndTongueMeshes) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"teeth_base.obj", "tongue01.obj"}) {
    const Mesh cage = head::read_obj(data / "makehuman" / name);
    EXPECT_EQ(cage.groups, std::vector<std::string>{"default"}) << name;
    const head::MeshCheck check = head::check_mesh(cage);
    std::cout << name << ": " << cage.vertex_count() << " vertices, " << cage.face_count()
              << " faces; " << check.summary() << "\n";
    const Refined r = refine(cage, 1);
    EXPECT_EQ(r.triangles.size(), static_cast<std::size_t>(3 * 2 * 4 * cage.face_count()));
    EXPECT_EQ(r.triangle_uv_indices.size(), r.triangles.size());
  }
}

}  // namespace
}  // namespace speechface::head
