#include "head/mesh.h"
#include "head/test_meshes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "testing.h"

namespace speechface::head {
namespace {

using testing::TempDir;

std::filesystem::path write_text(const TempDir& dir, const std::string& name,
                                 const std::string& text) {
  const auto path = dir.path() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using test_meshes::cube;

TEST(ReadObj, PolygonsGroupsUvsAndRelativeIndices) {
  TempDir dir;
  const auto path = write_text(dir, "a.obj",
                               "# comment\n"
                               "mtllib none.mtl\n"
                               "o thing\n"
                               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1.25\n"
                               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                               "vn 0 0 1\n"
                               "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                               "g top  side\n"
                               "f -4/-4 -3/-3 -1/-1\r\n"
                               "g lid\n"
                               "f 3/3 4/4 5/5\n"
                               "g top side\n"
                               "f 4/4 1/1 5/5");  // last line without a newline
  const Mesh m = read_obj(path);
  ASSERT_EQ(m.vertex_count(), 5);
  EXPECT_EQ(m.positions[4], Eigen::Vector3f(0.5f, 0.5f, 1.25f));
  EXPECT_EQ(m.uvs.size(), 5u);
  EXPECT_EQ(m.face_sizes, (std::vector<int>{4, 3, 3, 3}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3, 1, 2, 4, 2, 3, 4, 3, 0, 4}));
  EXPECT_EQ(m.face_uvs, m.face_vertices);
  EXPECT_EQ(m.groups, (std::vector<std::string>{"thing", "top side", "lid"}));
  EXPECT_EQ(m.face_group, (std::vector<int>{0, 1, 2, 1}));
}

TEST(ReadObj, FacesBeforeAnyGroupAreDefaultAndUvsAreOptional) {
  TempDir dir;
  const Mesh m = read_obj(write_text(dir, "b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(m.groups, std::vector<std::string>{"default"});
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.face_uvs.empty());
}

TEST(ReadObj, ErrorsNameFileAndLine) {
  TempDir dir;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const auto expect_error = [&](const std::string& text, const std::string& where,
                                const std::string& what) {
    const auto path = write_text(dir, "bad.obj", text);
    const std::string message = testing::error_message([&] { read_obj(path); });
    const std::string place = path.string() + (where.empty() ? "" : ":" + where) + ": ";
    EXPECT_EQ(message.rfind(place, 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  };
  expect_error(tri + "f 1 2 4\n", "4", "vertex index 4 is beyond the file's 3 vertices");
  expect_error(tri + "f 1 2 -4\n", "4", "no valid vertex index");
  expect_error(tri + "f 1 2 x\n", "4", "no valid vertex index");
  expect_error(tri + "f 1 2\n", "4", "expected 3 or more");
  expect_error("v 0 0 0\nv 1 zero 0\n", "2", "\"zero\", expected a finite number");
  expect_error("v 0 0\n", "1", "expected 3 to 7");
  expect_error("v 0 0 nan\n", "1", "expected a finite number");
  expect_error(tri + "vt 0 0\nf 1/1 2/1 3\n", "5", "only some of its corners");
  expect_error(tri + "vt 0 0\nf 1/1 2/1 3/1\nf 1 2 3\n", "6", "lacks texture coordinates");
  expect_error(tri + "vt 0 0\nf 1/1 2/2 3/1\n", "5", "texture index 2 is beyond");
  expect_error("# nothing\n", "", "no faces");
  EXPECT_NE(
      testing::error_message([&] { read_obj(dir.path() / "missing.obj"); }).find("missing.obj: cannot open"),
      std::string::npos);
}

TEST(WriteObj, RoundTripsExactlyAndDeterministically) {
  TempDir dir;
  Mesh m = cube();
  m.positions[3] = Eigen::Vector3f(0.1f, -1e-7f, 123456.789f);  // digits that must survive
  for (int i = 0; i < 8; ++i) m.uvs.emplace_back(static_cast<float>(i) / 7.f, 1.f / 3.f);
  m.face_uvs = m.face_vertices;
  m.groups = {"a", "b"};
  m.face_group = {0, 0, 1, 1, 0, 1};  // groups interleave: `g` lines repeat
  const auto first = dir.path() / "one.obj", second = dir.path() / "sub" / "two.obj";
  write_obj(first, m);
  write_obj(second, m);
  EXPECT_EQ(read_text(first), read_text(second));
  const Mesh back = read_obj(first);
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(back.uvs, m.uvs);
  EXPECT_EQ(back.face_sizes, m.face_sizes);
  EXPECT_EQ(back.face_vertices, m.face_vertices);
  EXPECT_EQ(back.face_uvs, m.face_uvs);
  EXPECT_EQ(back.face_group, m.face_group);
  EXPECT_EQ(back.groups, m.groups);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_FALSE(is_partial_output(entry.path())) << entry.path();
}

TEST(WriteObj, RefusesInconsistentMeshAndLeavesNothing) {
  TempDir dir;
  Mesh m = cube();
  m.face_vertices[5] = 8;
  const auto path = dir.path() / "bad.obj";
  EXPECT_NE(
      testing::error_message([&] { write_obj(path, m); }).find("face_vertices[5] = 8 is outside the 8 positions"),
      std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(CheckMesh, ClosedCubeIsClean) {
  const MeshCheck c = check_mesh(cube());
  EXPECT_EQ(c.edges, 12);
  EXPECT_EQ(c.boundary_edges, 0);
  EXPECT_TRUE(c.boundary_loops.empty());
  EXPECT_EQ(c.non_manifold_edges + c.inconsistent_edges + c.non_manifold_vertices +
                c.degenerate_faces + c.unreferenced_vertices,
            0)
      << c.summary();
  EXPECT_TRUE(c.refinable());
}

TEST(CheckMesh, FindsHoleFlippedFaceAndUnreferencedVertex) {
  Mesh open = cube();
  open.face_sizes.pop_back();
  open.face_group.pop_back();
  open.face_vertices.resize(20);
  open.positions.emplace_back(5.f, 5.f, 5.f);
  MeshCheck c = check_mesh(open);
  EXPECT_EQ(c.boundary_edges, 4);
  EXPECT_EQ(c.boundary_loops, std::vector<int>{4});
  EXPECT_EQ(c.unreferenced_vertices, 1);
  EXPECT_TRUE(c.refinable());

  Mesh flipped = cube();
  std::reverse(flipped.face_vertices.begin(), flipped.face_vertices.begin() + 4);
  c = check_mesh(flipped);
  EXPECT_EQ(c.inconsistent_edges, 4) << c.summary();
  EXPECT_FALSE(c.refinable());
  EXPECT_NE(c.summary().find("inconsistently oriented edge"), std::string::npos);
}

TEST(CheckMesh, FindsNonManifoldEdgeBowTieAndDegenerateFaces) {
  Mesh fin;  // three triangles on one edge 0-1
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.face_vertices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  fin.face_sizes = {3, 3, 3};
  fin.face_group = {0, 0, 0};
  fin.groups = {"g"};
  MeshCheck c = check_mesh(fin);
  EXPECT_EQ(c.non_manifold_edges, 1);
  EXPECT_FALSE(c.refinable());
  EXPECT_NE(c.summary().find("non-manifold edge 0-1 (3 faces)"), std::string::npos) << c.summary();

  Mesh bow;  // two triangles sharing only vertex 0
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bow.face_vertices = {0, 1, 2, 0, 3, 4};
  bow.face_sizes = {3, 3};
  bow.face_group = {0, 0};
  bow.groups = {"g"};
  c = check_mesh(bow);
  EXPECT_EQ(c.non_manifold_vertices, 1);
  EXPECT_EQ(c.boundary_loops, (std::vector<int>{6}));  // one boundary through the tie point
  EXPECT_TRUE(c.refinable());

  Mesh flat = bow;
  flat.positions[2] = {2, 0, 0};            // face 0 collinear
  flat.face_vertices = {0, 1, 2, 0, 3, 3};  // face 1 repeats a vertex
  c = check_mesh(flat);
  EXPECT_EQ(c.degenerate_faces, 2) << c.summary();
  EXPECT_FALSE(c.refinable());
}

TEST(Extract, RenumbersVerticesAndMapsBack) {
  Mesh m = cube();
  m.groups = {"bottom", "rest"};
  m.face_group = {0, 1, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) m.uvs.emplace_back(static_cast<float>(i), 0.f);
  m.face_uvs = m.face_vertices;
  // Faces of "rest" whose vertices all have x > 0: only the +x face (1 3 7 5).
  const std::vector<std::string> rest = {"rest"};
  const Extracted e = extract_groups(m, rest, [](const Eigen::Vector3f& p) { return p.x() > 0; });
  EXPECT_EQ(e.original_face, std::vector<int>{5});
  EXPECT_EQ(e.original_vertex, (std::vector<int>{1, 3, 5, 7}));
  ASSERT_EQ(e.mesh.face_count(), 1);
  for (std::size_t c = 0; c < 4; ++c) {
    const int original = m.face_vertices[20 + c];
    const int now = e.mesh.face_vertices[c];
    EXPECT_EQ(e.original_vertex[static_cast<std::size_t>(now)], original);
    EXPECT_EQ(e.mesh.positions[static_cast<std::size_t>(now)],
              m.positions[static_cast<std::size_t>(original)]);
    EXPECT_EQ(e.mesh.uvs[static_cast<std::size_t>(e.mesh.face_uvs[c])].x(),
              static_cast<float>(original));
  }
  EXPECT_EQ(e.mesh.groups, std::vector<std::string>{"rest"});
  EXPECT_EQ(check_mesh(e.mesh).boundary_loops, std::vector<int>{4});

  const std::vector<std::string> unknown = {"lid"};
  EXPECT_NE(
      testing::error_message([&] { extract_groups(m, unknown); }).find("no group \"lid\" (groups: bottom, rest)"),
      std::string::npos);
}

// The real third-party mesh: MakeHuman hm08 (facts from ../shared/data/README.md).
class MakeHuman : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto dir = testing::shared_data_dir();
    if (!dir.empty()) mesh_ = new Mesh(read_obj(dir / "makehuman" / "base.obj"));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    mesh_ = nullptr;
  }
  static Mesh* mesh_;
};
Mesh* MakeHuman::mesh_ = nullptr;

TEST_F(MakeHuman, ReadsTheDocumentedCounts) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const Mesh& m = *mesh_;
  EXPECT_EQ(m.vertex_count(), 19158);
  EXPECT_EQ(m.face_count(), 18486);
  EXPECT_TRUE(std::all_of(m.face_sizes.begin(), m.face_sizes.end(), [](int n) { return n == 4; }));
  EXPECT_EQ(m.face_uvs.size(), m.face_vertices.size());
  for (const char* name :
       {"body", "helper-upper-teeth", "helper-lower-teeth", "helper-tongue", "joint-jaw"})
    EXPECT_GE(m.group_index(name), 0) << name;
  // Repeated `g` lines (the eyelash groups alternate) name one group each.
  EXPECT_EQ(std::set<std::string>(m.groups.begin(), m.groups.end()).size(), m.groups.size());
  // Decimetres: the body spans y = -8.17 .. 8.49.
  const std::vector<std::string> body = {"body"};
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : extract_groups(m, body).mesh.positions)
    lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  EXPECT_NEAR(lo, -8.17f, 0.01f);
  EXPECT_NEAR(hi, 8.49f, 0.01f);
}

TEST_F(MakeHuman, HeadRegionTeethAndTongueExtract) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const Mesh& m = *mesh_;
  const auto above_neck = [](const Eigen::Vector3f& p) { return p.y() > 6.0f; };
  const std::vector<std::string> body = {"body"};

  const Extracted whole_body = extract_groups(m, body);
  const auto head_vertices =
      std::count_if(whole_body.mesh.positions.begin(), whole_body.mesh.positions.end(), above_neck);
  EXPECT_EQ(head_vertices, 4244);  // the README's count

  const Extracted head = extract_groups(m, body, above_neck);
  EXPECT_GT(head.mesh.vertex_count(), 4000);
  EXPECT_LE(head.mesh.vertex_count(), 4244);
  for (std::size_t v = 0; v < head.original_vertex.size(); ++v)
    EXPECT_EQ(head.mesh.positions[v],
              m.positions[static_cast<std::size_t>(head.original_vertex[v])]);
  const MeshCheck check = check_mesh(head.mesh);
  EXPECT_TRUE(check.refinable()) << check.summary();
  EXPECT_EQ(check.unreferenced_vertices, 0);
  EXPECT_GE(check.boundary_loops.size(), 1u) << "the neck cut is a hole";
  std::cout << "MakeHuman head: " << head.mesh.vertex_count() << " vertices, "
            << head.mesh.face_count() << " faces; " << check.summary() << "\n";

  for (const char* name : {"helper-upper-teeth", "helper-lower-teeth", "helper-tongue"}) {
    const std::vector<std::string> group = {name};
    const Extracted part = extract_groups(m, group);
    EXPECT_GT(part.mesh.face_count(), 10) << name;
    EXPECT_EQ(part.mesh.groups, group);
    const MeshCheck part_check = check_mesh(part.mesh);
    EXPECT_TRUE(part_check.refinable()) << name << ": " << part_check.summary();
    std::cout << name << ": " << part.mesh.vertex_count() << " vertices, " << part.mesh.face_count()
              << " faces; " << part_check.summary() << "\n";
  }
}

}  // namespace
}  // namespace speechface::head
