// Marker binding files: both ways of placing a marker, the errors, and the MakeHuman head.
#include "rig/binding.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "core/error.h"
#include "testing.h"

namespace speechface::rig {
namespace {

// A 2 x 2 grid of unit quads in the z = 0 plane plus a triangle in group "other" above it.
head::Mesh small_mesh() {
  head::Mesh m;
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 2; ++x) m.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  m.groups = {"skin", "other"};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      m.face_sizes.push_back(4);
      m.face_vertices.insert(m.face_vertices.end(), {a, a + 1, a + 4, a + 3});
      m.face_group.push_back(0);
    }
  m.positions.emplace_back(0.0f, 0.0f, 5.0f);
  m.positions.emplace_back(1.0f, 0.0f, 5.0f);
  m.positions.emplace_back(0.0f, 1.0f, 5.0f);
  m.face_sizes.push_back(3);
  m.face_vertices.insert(m.face_vertices.end(), {9, 10, 11});
  m.face_group.push_back(1);
  return m;
}

std::filesystem::path write(const testing::TempDir& dir, const std::string& text) {
  const auto path = dir.path() / "binding.toml";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::filesystem::path& path, const head::Mesh& mesh) {
  try {
    read_binding(path, mesh);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Binding, PositionsSnapToTheNearestSurfacePointOfTheSnapGroups) {
  testing::TempDir dir;
  const auto path = write(dir,
                          "format = \"speechface-binding\"\nversion = 1\nsnap_groups = [\"skin\"]\n"
                          "[markers.lip_upper]\nposition = [1.5, 0.25, 3.0]\n"
                          "[markers.head_1]\nposition = [5.0, 1.0, -2.0]\n");
  const std::vector<MarkerBinding> b = read_binding(path, small_mesh());
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].name, "lip_upper");
  // Straight below on the grid, not on the nearer triangle of group "other" (z = 5).
  EXPECT_NEAR((b[0].position - Eigen::Vector3f(1.5f, 0.25f, 0.0f)).norm(), 0.0f, 1e-5f);
  EXPECT_EQ(b[0].face, 1);
  EXPECT_NEAR(b[0].barycentric.sum(), 1.0f, 1e-5f);
  // Outside the grid: its nearest point is on the border.
  EXPECT_NEAR((b[1].position - Eigen::Vector3f(2.0f, 1.0f, 0.0f)).norm(), 0.0f, 1e-5f);
}

TEST(Binding, FaceAndBarycentricGiveThatPoint) {
  testing::TempDir dir;
  const auto path = write(dir,
                          "[markers.cheek_3]\nface = 3\ntriangle = 1\nbarycentric = [0.5, 0.25, 0.25]\n");
  const std::vector<MarkerBinding> b = read_binding(path, small_mesh());
  ASSERT_EQ(b.size(), 1u);
  // Face 3 is (4, 5, 8, 7); triangle 1 of its fan is (4, 8, 7).
  EXPECT_EQ(b[0].vertices, (std::array<int, 3>{4, 8, 7}));
  EXPECT_NEAR((b[0].position - Eigen::Vector3f(1.25f, 1.5f, 0.0f)).norm(), 0.0f, 1e-5f);
}

TEST(Binding, ErrorsNameFileLineAndColumn) {
  testing::TempDir dir;
  const head::Mesh mesh = small_mesh();
  const auto check = [&](const std::string& text, const std::string& where, const std::string& what) {
    const auto path = write(dir, text);
    const std::string e = error_of(path, mesh);
    EXPECT_NE(e.find(path.string() + ":" + where), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  check("[markers.lip_middle]\nposition = [0, 0, 0]\n", "1:10", "unknown marker \"lip_middle\"");
  check("[markers.lip_upper]\nposition = [0, 0, 0]\ncolour = 1\n", "3:1", "unknown key \"colour\"");
  check("scale = 2\n[markers.lip_upper]\nposition = [0, 0, 0]\n", "1:1", "unknown key \"scale\"");
  check("[markers.lip_upper]\nface = 9\nbarycentric = [1, 0, 0]\n", "2:8", "face must be an index in 0..4");
  check("[markers.lip_upper]\nface = 0\nbarycentric = [0.5, 0.2, 0.2]\n", "3:15", "sum to 1");
  check("[markers.lip_upper]\nposition = [0, 0]\n", "2:12", "array of 3 numbers");
  check("snap_groups = [\"hair\"]\n[markers.lip_upper]\nposition = [0, 0, 0]\n", "1:16", "no group \"hair\"");
  check("[markers.lip_upper]\nposition = [0, 0, 0\n", "2:", "");
  check("version = 2\n[markers.lip_upper]\nposition = [0, 0, 0]\n", "1:11", "version must be 1");
}

TEST(Binding, RepeatedMarkersAreRejectedByTheTomlReader) {
  testing::TempDir dir;
  const auto path = write(dir, "[markers.lip_upper]\nposition = [0, 0, 0]\n[markers.lip_upper]\nposition = [1, 0, 0]\n");
  EXPECT_NE(error_of(path, small_mesh()).find(path.string() + ":3"), std::string::npos);
}

TEST(Binding, WriteThenReadRoundTrips) {
  testing::TempDir dir;
  const std::vector<MarkerPlacement> placed = {{"lip_corner", Eigen::Vector3f(0.3f, 1.7f, 0.0f), "a note"},
                                               {"head_2", Eigen::Vector3f(2.0f, 2.0f, 0.0f), ""}};
  write_binding(dir.path() / "b.toml", {"two lines\nof comment", "mm", "left", {"skin"}}, placed);
  const std::vector<MarkerBinding> b = read_binding(dir.path() / "b.toml", small_mesh());
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].name, "lip_corner");
  EXPECT_LT((b[0].position - placed[0].position).norm(), 1e-6f);
  EXPECT_LT((b[1].position - placed[1].position).norm(), 1e-6f);
}

// The MakeHuman binding shipped in assets/ places all 18 markers on the head region of the
// real MakeHuman mesh, each within 0.5 mm (0.005 dm) of its stated position.
TEST(Binding, MakeHumanBindingSitsOnTheRealHead) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const auto mesh_path = data / "makehuman" / "base.obj";
  SPEECHFACE_REQUIRE(std::filesystem::exists(mesh_path), mesh_path << " is missing");
  const auto binding = std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets" / "makehuman" / "binding.toml";
  const head::Mesh mesh = head::read_obj(mesh_path);
  const std::vector<MarkerBinding> bound = read_binding(binding, mesh);
  ASSERT_EQ(bound.size(), 18u);

  // The stated positions, read back as plain numbers.
  std::ifstream in(binding);
  std::map<std::string, Eigen::Vector3f> stated;
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("[markers.", 0) == 0) current = line.substr(9, line.size() - 10);
    float x, y, z;
    if (std::sscanf(line.c_str(), "position = [%f, %f, %f]", &x, &y, &z) == 3) stated[current] = {x, y, z};
  }
  const int body = mesh.group_index("body");
  for (const MarkerBinding& b : bound) {
    ASSERT_TRUE(stated.count(b.name)) << b.name;
    EXPECT_LT((b.position - stated[b.name]).norm(), 0.005f) << b.name;
    EXPECT_EQ(mesh.face_group[static_cast<size_t>(b.face)], body) << b.name;
    EXPECT_GT(b.position.y(), 6.0f) << b.name;  // the head region
  }
}

}  // namespace
}  // namespace speechface::rig
