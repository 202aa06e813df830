// The default head: bytes, dimensions, topology, the closed mouth, groups, its binding.
#include "rig/head_generator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "testing.h"

namespace speechface::rig {
namespace {

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const GeneratedHead& head() {
  static const GeneratedHead generated = generate_head();
  return generated;
}

// Vertices used by the faces of one group.
std::set<int> group_vertices(const head::Mesh& mesh, const std::string& group) {
  const int g = mesh.group_index(group);
  const std::vector<int> offsets = mesh.face_offsets();
  std::set<int> vertices;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == g)
      for (int c = offsets[static_cast<size_t>(f)]; c < offsets[static_cast<size_t>(f) + 1]; ++c)
        vertices.insert(mesh.face_vertices[static_cast<size_t>(c)]);
  return vertices;
}

// Two processes writing the same bytes: e2e.head_make_same_bytes (tests/e2e/head_make.cmake).
TEST(HeadGenerator, WhatIsWrittenReadsBackAsTheHeadGenerated) {
  testing::TempDir dir;
  write_head(head(), dir.path());
  const std::string obj = read_bytes(dir.path() / "head.obj");
  EXPECT_GT(obj.size(), 1000u);
  const head::Mesh back = head::read_obj(dir.path() / "head.obj");
  ASSERT_EQ(back.vertex_count(), head().mesh.vertex_count());
  ASSERT_EQ(back.face_count(), head().mesh.face_count());
  EXPECT_EQ(back.face_vertices, head().mesh.face_vertices);
  float worst = 0;
  for (int v = 0; v < back.vertex_count(); ++v)
    worst = std::max(worst, (back.positions[static_cast<size_t>(v)] - head().mesh.positions[static_cast<size_t>(v)]).norm());
  EXPECT_LT(worst, 1e-4f);  // written with enough digits for a tenth of a micrometre
}

TEST(HeadGenerator, HasEveryGroup) {
  for (const char* group : {"skin", "eye_left", "eye_right", "teeth_upper", "teeth_lower", "palate", "tongue"}) {
    EXPECT_GE(head().mesh.group_index(group), 0) << group;
    EXPECT_GT(group_vertices(head().mesh, group).size(), 8u) << group;
  }
}

TEST(HeadGenerator, HasAnAdultsDimensions) {
  const head::Mesh& mesh = head().mesh;
  // Chin to vertex: the skin above the neck (the chin is the lowest point in front of the throat).
  float top = -1e9f, chin = 1e9f;
  for (int v : group_vertices(mesh, "skin")) {
    const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(v)];
    top = std::max(top, p.y());
    if (p.z() > -25.0f) chin = std::min(chin, p.y());
  }
  EXPECT_GE(top - chin, 200.0f);
  EXPECT_LE(top - chin, 260.0f);
  const float mouth = (mesh.positions[static_cast<size_t>(head().mouth_corner_left)] -
                       mesh.positions[static_cast<size_t>(head().mouth_corner_right)]).norm();
  EXPECT_GE(mouth, 40.0f);
  EXPECT_LE(mouth, 60.0f);
  // The face looks along +z: the nose tip is the skin's most forward point, above the mouth.
  const auto skin = group_vertices(mesh, "skin");
  const int tip = *std::max_element(skin.begin(), skin.end(), [&](int a, int b) {
    return mesh.positions[static_cast<size_t>(a)].z() < mesh.positions[static_cast<size_t>(b)].z();
  });
  EXPECT_GT(mesh.positions[static_cast<size_t>(tip)].y(), 15.0f);
  EXPECT_LT(mesh.positions[static_cast<size_t>(tip)].y(), 50.0f);
}

TEST(HeadGenerator, SkinIsAllQuadsAndRefinable) {
  const head::Mesh& mesh = head().mesh;
  const int skin = mesh.group_index("skin");
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == skin) {
      ASSERT_EQ(mesh.face_sizes[static_cast<size_t>(f)], 4) << f;
    }
  const head::MeshCheck check = head::check_mesh(mesh);
  EXPECT_TRUE(check.refinable()) << check.summary();
  EXPECT_EQ(check.unreferenced_vertices, 0);
  // The only hole is the neck cut: one loop.
  EXPECT_EQ(check.boundary_loops.size(), 1u) << check.summary();
  ASSERT_FALSE(mesh.uvs.empty());
  EXPECT_EQ(mesh.face_uvs.size(), mesh.face_vertices.size());
}

// Every closed part faces outward: its signed volume is positive, also box by box for the
// teeth (a tooth turned inside out would still be a consistent mesh). The skin faces out
// too: the face normal at the forehead points forward.
TEST(HeadGenerator, SurfacesFaceOutward) {
  const head::Mesh& mesh = head().mesh;
  const std::vector<int> offsets = mesh.face_offsets();
  const auto face_volume = [&](int f) {
    double v = 0;
    const int* c = &mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(f)])];
    for (int t = 0; t + 2 < mesh.face_sizes[static_cast<size_t>(f)]; ++t) {
      const Eigen::Vector3d a = mesh.positions[static_cast<size_t>(c[0])].cast<double>();
      const Eigen::Vector3d b = mesh.positions[static_cast<size_t>(c[t + 1])].cast<double>();
      const Eigen::Vector3d d = mesh.positions[static_cast<size_t>(c[t + 2])].cast<double>();
      v += a.dot(b.cross(d)) / 6.0;
    }
    return v;
  };
  std::map<int, double> volume;
  std::map<int, std::vector<int>> faces;
  for (int f = 0; f < mesh.face_count(); ++f) {
    volume[mesh.face_group[static_cast<size_t>(f)]] += face_volume(f);
    faces[mesh.face_group[static_cast<size_t>(f)]].push_back(f);
  }
  for (const char* g : {"eye_left", "eye_right", "palate", "tongue"})
    EXPECT_GT(volume[mesh.group_index(g)], 100.0) << g;
  const double eye = volume[mesh.group_index("eye_left")];
  EXPECT_NEAR(eye, 4.0 / 3.0 * 3.14159265 * 12 * 12 * 12, 0.1 * eye);
  for (const char* g : {"teeth_upper", "teeth_lower"}) {
    const std::vector<int>& list = faces[mesh.group_index(g)];
    ASSERT_EQ(list.size() % 6, 0u) << g;
    for (size_t box = 0; box < list.size(); box += 6) {
      double v = 0;
      for (size_t i = 0; i < 6; ++i) v += face_volume(list[box + i]);
      EXPECT_GT(v, 50.0) << g << " tooth " << box / 6;
    }
  }
  // Skin: the face nearest the forehead point (0, 120, front) has a normal pointing forward.
  const int skin = mesh.group_index("skin");
  int best = -1;
  float best_d = 1e9f;
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.face_group[static_cast<size_t>(f)] != skin) continue;
    const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(f)])])];
    const float d = (p - Eigen::Vector3f(0, 120, 0)).norm();
    if (p.z() > -40 && d < best_d) best_d = d, best = f;
  }
  ASSERT_GE(best, 0);
  const int* c = &mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(best)])];
  const Eigen::Vector3f n = (mesh.positions[static_cast<size_t>(c[1])] - mesh.positions[static_cast<size_t>(c[0])])
                                .cross(mesh.positions[static_cast<size_t>(c[2])] - mesh.positions[static_cast<size_t>(c[0])]);
  EXPECT_GT(n.z(), 0.0f);
}

TEST(HeadGenerator, OnlyThePolesHaveHighValence) {
  const head::Mesh& mesh = head().mesh;
  std::map<int, std::set<int>> neighbours;
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int n = mesh.face_sizes[static_cast<size_t>(f)];
    for (int i = 0; i < n; ++i) {
      const int a = mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(f)] + i)];
      const int b = mesh.face_vertices[static_cast<size_t>(offsets[static_cast<size_t>(f)] + (i + 1) % n)];
      neighbours[a].insert(b);
      neighbours[b].insert(a);
    }
  }
  int high = 0;
  for (const auto& [v, n] : neighbours)
    if (n.size() > 6) {
      ++high;
      // The mouth pole sits deep inside the head, behind the lips.
      EXPECT_LT(mesh.positions[static_cast<size_t>(v)].z(), -40.0f);
    }
  EXPECT_EQ(high, 1);
}

TEST(HeadGenerator, LipsAreClosedAtRest) {
  const head::Mesh& mesh = head().mesh;
  ASSERT_GE(head().mouth_line.size(), 10u);
  for (const auto& [upper, lower] : head().mouth_line) {
    const Eigen::Vector3f& u = mesh.positions[static_cast<size_t>(upper)];
    const Eigen::Vector3f& l = mesh.positions[static_cast<size_t>(lower)];
    EXPECT_LE((u - l).norm(), 1.0f) << "upper " << upper << " lower " << lower;
    EXPECT_GT(u.y(), l.y()) << "upper " << upper << " lower " << lower;
  }
  // The mouth line is at the origin's height and the corners mirror each other.
  const Eigen::Vector3f& left = mesh.positions[static_cast<size_t>(head().mouth_corner_left)];
  const Eigen::Vector3f& right = mesh.positions[static_cast<size_t>(head().mouth_corner_right)];
  EXPECT_NEAR(left.y(), 0.0f, 6.0f);
  EXPECT_FLOAT_EQ(left.x(), -right.x());
  EXPECT_GT(left.x(), 0.0f);
}

TEST(HeadGenerator, IsMirrorSymmetric) {
  const head::Mesh& mesh = head().mesh;
  std::multiset<std::tuple<float, float, float>> points, mirrored;
  for (int v : group_vertices(mesh, "skin")) {
    const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(v)];
    points.insert({p.x(), p.y(), p.z()});
    mirrored.insert({-p.x(), p.y(), p.z()});
  }
  EXPECT_TRUE(points == mirrored);
}

TEST(HeadGenerator, BindingResolvesOntoTheSurface) {
  testing::TempDir dir;
  write_head(head(), dir.path());
  const head::Mesh mesh = head::read_obj(dir.path() / "head.obj");
  const std::vector<MarkerBinding> bound = read_binding(dir.path() / "binding.toml", mesh);
  ASSERT_EQ(bound.size(), face_marker_names().size() + head_marker_names().size());
  std::map<std::string, Eigen::Vector3f> stated;
  for (const MarkerPlacement& m : head().markers) stated[m.name] = m.position;
  const int skin = mesh.group_index("skin");
  for (const MarkerBinding& b : bound) {
    ASSERT_TRUE(stated.count(b.name)) << b.name;
    EXPECT_LT((b.position - stated[b.name]).norm(), 0.5f) << b.name;
    EXPECT_EQ(mesh.face_group[static_cast<size_t>(b.face)], skin) << b.name;
  }
  // Face markers on the left half (x >= 0), lip markers near the mouth, head markers above it.
  for (const std::string& name : face_marker_names()) EXPECT_GE(stated[name].x(), -1e-3f) << name;
  EXPECT_GT(stated["lip_upper"].y(), stated["lip_lower"].y());
  EXPECT_LT(stated["lip_upper"].norm(), 15.0f);
  for (const std::string& name : head_marker_names()) EXPECT_GT(stated[name].y(), 50.0f) << name;
}

}  // namespace
}  // namespace speechface::rig
