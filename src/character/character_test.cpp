#include "character/character.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "core/shape_names.h"
#include "head/head_loader.h"
#include "testing.h"

namespace speechface::character {
namespace {
namespace fs = std::filesystem;

const fs::path kShipped = fs::path(SPEECHFACE_SOURCE_DIR) / "assets/characters/facecap/FaceCapHeadGeneric.fbx";

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

const head::Shape* shape_named(const head::Rig& rig, const std::string& canonical) {
  for (const head::Shape& s : rig.shapes)
    if (canonical_shape_name(s.name).value_or("") == canonical) return &s;
  return nullptr;
}

// The demo's character is the shared one, unchanged (tools/make-characters copies it).
TEST(CharacterFile, TheShippedFaceCapHeadIsTheSharedOne) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  EXPECT_TRUE(bytes_of(kShipped) == bytes_of(data / "arkit/facecap/FaceCapHeadGeneric.fbx"))
      << "run tools/make-characters";
}

// Face Cap's FBX as the renderer sees it: its four meshes, its 52 ARKit shapes under its own
// spelling, a head of a head's size in mm with the lips at the origin, one welded surface.
TEST(CharacterFile, FaceCapReadsAsAHeadInMillimetresWithItsArkitShapes) {
  const Character c = read_character(kShipped);
  EXPECT_EQ(c.rig.cage.groups, (std::vector<std::string>{"head", "eyeLeft", "eyeRight", "teeth"}));
  std::set<std::string> canonical;
  for (const head::Shape& s : c.rig.shapes) canonical.insert(canonical_shape_name(s.name).value_or("?" + s.name));
  EXPECT_EQ(canonical, std::set<std::string>(arkit_shape_names().begin(), arkit_shape_names().end()));
  EXPECT_NE(shape_named(c.rig, "eyeBlinkLeft"), nullptr);
  EXPECT_EQ(shape_named(c.rig, "eyeBlinkLeft")->name, "eyeBlink_L");  // the file's spelling is kept

  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const Eigen::Vector3f& p : c.rig.cage.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3f size = hi - lo;
  std::printf("Face Cap: %d cage vertices, %d faces, %.0f x %.0f x %.0f mm, %g mm per unit\n", c.rig.cage.vertex_count(),
              c.rig.cage.face_count(), size.x(), size.y(), size.z(), c.mm_per_unit);
  EXPECT_GT(size.y(), 150.0f) << "a head is 20-30 cm tall";
  EXPECT_LT(size.y(), 400.0f);
  ASSERT_TRUE(c.mouth_found);
  // The lips meet at the origin: mouthClose moves vertices within a few mm of it.
  const head::Shape* close = shape_named(c.rig, "mouthClose");
  ASSERT_NE(close, nullptr);
  float nearest = 1e30f;
  for (int v : close->vertices) nearest = std::min(nearest, c.rig.cage.positions[static_cast<size_t>(v)].norm());
  EXPECT_LT(nearest, 5.0f);
  // Welded: the head mesh is one surface (assimp's FBX reader gives a vertex per corner),
  // so Catmull-Clark takes it with no cracks along the UV seams.
  const head::MeshCheck check = head::check_mesh(c.rig.cage);
  EXPECT_TRUE(check.refinable()) << check.summary();
  EXPECT_LT(c.rig.cage.vertex_count(), 2 * 2659 + 2000) << "welded by position, not one vertex per corner";
  // jawOpen moves the chin down.
  const head::Shape* jaw = shape_named(c.rig, "jawOpen");
  ASSERT_NE(jaw, nullptr);
  float lowest = 0.0f;
  for (const Eigen::Vector3f& d : jaw->deltas) lowest = std::min(lowest, d.y());
  EXPECT_LT(lowest, -5.0f);
  // Its embedded texture (a grey clay, 1024 x 1024) on every mesh, white multiplying it (FBX).
  for (const std::string& g : c.rig.cage.groups) {
    ASSERT_TRUE(c.textures.count(g)) << g;
    EXPECT_EQ(c.textures.at(g).width, 1024);
    EXPECT_EQ(c.textures.at(g).height, 1024);
    EXPECT_EQ(c.base_colours.at(g), glm::vec3(1.0f)) << g;
  }
  const head::ObjectTexture& skin = c.textures.at("head");
  double r = 0, b = 0;
  for (size_t p = 0; p < skin.rgba.size(); p += 4) r += skin.rgba[p], b += skin.rgba[p + 2];
  const double texels = static_cast<double>(skin.rgba.size() / 4);
  EXPECT_GT(r / texels, 60.0);
  EXPECT_LT(std::abs(r - b) / texels, 8.0) << "grey";
}

TEST(CharacterFile, ItRefinesIntoTheRenderersGeometryWithItsShapesAsTargets) {
  const Character c = read_character(kShipped);
  const head::HeadGeometry g = head::head_from_rig(c.rig, 1);
  EXPECT_EQ(g.components, 0);
  EXPECT_EQ(g.shape_names.size(), 52u);
  EXPECT_EQ(g.objects.size(), 4u);
  EXPECT_GT(g.triangle_count(), 4u * 8042u / 2);
}

// A character whose jaw is a bone (no jawOpen shape): the jaw's vertices are the ones its
// bone and the bones under it are skinned to, turned about the bone's bind-pose origin; with
// a jawOpen shape the bone is left alone (the shape opens the jaw; both would open it twice).
TEST(CharacterFile, ASkinnedJawOpensAboutItsBoneWhenNoJawOpenShapeDoes) {
  testing::TempDir dir;
  const Character c = read_character(testing::write_skinned_jaw_gltf(dir.path(), "mouthFunnel"));
  EXPECT_EQ(c.jaw_bone, "Jaw");
  EXPECT_NEAR(c.rig.jaw.pivot.x(), 0.0f, 1e-3f);
  EXPECT_NEAR(c.rig.jaw.pivot.y(), 10.0f, 1e-3f);
  EXPECT_NEAR(c.rig.jaw.pivot.z(), -20.0f, 1e-3f);
  // The two rows below the mouth line, the bottom one through teeth_lower: 10 vertices.
  ASSERT_EQ(c.rig.jaw.vertices.size(), 10u);
  for (size_t k = 0; k < c.rig.jaw.vertices.size(); ++k) {
    EXPECT_LT(c.rig.cage.positions[static_cast<size_t>(c.rig.jaw.vertices[k])].y(), 0.0f);
    EXPECT_FLOAT_EQ(c.rig.jaw.weights[k], 1.0f);
  }
  // Opened by 0.3 rad, the chin turns down and back about the pivot; the upper rows stay.
  const head::HeadGeometry g = head::head_from_rig(c.rig, 0);
  const std::vector<glm::vec3> open = head::deform_control_cpu(g, {}, 0.3f);
  for (size_t v = 0; v < g.base.size(); ++v) {
    const glm::vec3 rest = g.base[v], arm = rest - g.jaw_pivot;
    if (rest.y >= 0.0f) {
      EXPECT_LT(glm::length(open[v] - rest), 1e-4f) << v;
      continue;
    }
    const glm::vec3 turned(arm.x, arm.y * std::cos(0.3f) - arm.z * std::sin(0.3f), arm.y * std::sin(0.3f) + arm.z * std::cos(0.3f));
    EXPECT_LT(glm::length(open[v] - (g.jaw_pivot + turned)), 1e-3f) << v;
    EXPECT_LT(open[v].y, rest.y) << "the chin goes down";
  }
  const Character shaped = read_character(testing::write_skinned_jaw_gltf(dir.path(), "jawOpen"));
  EXPECT_EQ(shaped.jaw_bone, "");
  EXPECT_TRUE(shaped.rig.jaw.vertices.empty());
}

TEST(CharacterFile, OnlyCharacterFilesAreCharacters) {
  EXPECT_TRUE(is_character_file("a/b.FBX"));
  EXPECT_TRUE(is_character_file("x.glb"));
  EXPECT_TRUE(is_character_file("x.gltf"));
  EXPECT_FALSE(is_character_file("rig/rig.json"));
  EXPECT_FALSE(is_character_file("head.obj"));
  EXPECT_EQ(anim_mesh_shape_name("blendShape1.jawOpen"), "jawOpen");
  EXPECT_EQ(anim_mesh_shape_name("jawOpen"), "jawOpen");
}

TEST(CharacterFile, ABrokenFileIsAnErrorNamingIt) {
  testing::TempDir dir;
  const fs::path bad = dir.path() / "broken.fbx";
  const std::string text = bytes_of(kShipped);
  std::ofstream(bad, std::ios::binary) << text.substr(0, text.size() / 3);  // cut mid-file
  const std::string e = testing::error_message([&] { read_character(bad); });
  EXPECT_NE(e.find("broken.fbx"), std::string::npos) << e;
  const fs::path glb = dir.path() / "empty.glb";
  std::ofstream(glb, std::ios::binary) << "glTF";
  const std::string e2 = testing::error_message([&] { read_character(glb); });
  EXPECT_NE(e2.find("empty.glb"), std::string::npos) << e2;
  EXPECT_NE(testing::error_message([&] { read_character(dir.path() / "missing.fbx"); }).find("missing.fbx"),
            std::string::npos);
}

}  // namespace
}  // namespace speechface::character
