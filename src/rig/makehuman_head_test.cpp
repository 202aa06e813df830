#include "rig/makehuman_head.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "core/error.h"
#include "head/followers.h"
#include "head/mesh.h"
#include "head/rig_file.h"
#include "rig/rig_builder.h"
#include "testing.h"

namespace speechface::rig {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// assets/head/ is what `speechface head make` writes from ../shared/data/makehuman, byte
// for byte (tools/make-default-head), so the shipped head is reproducible from its source.
TEST(MakeHumanHead, CommittedAssetsAreUpToDate) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  testing::TempDir dir;
  const fs::path binding = kSource / "assets/makehuman/binding.toml";
  write_makehuman_head(import_makehuman_head(data / "makehuman", binding, data / "arkit/hm08-targets"), binding, dir.path());
  for (const char* file : {"head.obj", "binding.toml", "shapes.json", "arkit.json", "followers.json", "PROVENANCE.md"})
    EXPECT_TRUE(read_bytes(kSource / "assets/head" / file) == read_bytes(dir.path() / file))
        << "assets/head/" << file << " differs from what head make writes: run tools/make-default-head";
}

TEST(MakeHumanHead, IsAHeadInMillimetresWithTheMouthAtTheOrigin) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  for (const char* group : {"skin", "eye_left", "eye_right", "teeth_upper", "teeth_lower", "tongue"})
    EXPECT_GE(mesh.group_index(group), 0) << group;
  Eigen::Vector3f lo = mesh.positions.front(), hi = lo;
  for (const Eigen::Vector3f& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // An adult head: about 150 mm wide at the ears, the crown 150-220 mm above the mouth.
  EXPECT_GT(hi.x() - lo.x(), 130.0f);
  EXPECT_LT(hi.x() - lo.x(), 260.0f);  // the neck's base may be wider than the head
  EXPECT_GT(hi.y(), 150.0f);
  EXPECT_LT(hi.y(), 220.0f);
  EXPECT_LT(lo.y(), -60.0f) << "the neck is cut above the chin";
  EXPECT_NEAR(hi.z(), 30.0f, 25.0f) << "the nose tip, in front of the mouth";
  // Mirror-symmetric: as far to the left as to the right (the skin: the hair has a parting).
  const int skin = mesh.group_index("skin");
  const std::vector<int> offsets = mesh.face_offsets();
  float left = 0.0f, right = 0.0f;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == skin)
      for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
        const float x = mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])].x();
        left = std::max(left, x), right = std::max(right, -x);
      }
  EXPECT_NEAR(left, right, 2.0f);
}

// MakeHuman's closure targets become the eyelids: each moves only its own side's lid (x
// positive = the subject's left), downwards, by about the eye's opening (8-16 mm).
TEST(MakeHumanHead, TheLidShapesCloseEachEyeDownwards) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const std::vector<head::Shape> shapes = head::read_shapes(kSource / "assets/head/shapes.json", mesh.vertex_count());
  int lids = 0;
  for (const head::Shape& s : shapes) {
    if (!s.name.starts_with("blink_")) continue;
    ++lids;
    const float side = s.name == "blink_left" ? 1.0f : -1.0f;
    ASSERT_TRUE(s.name == "blink_left" || s.name == "blink_right") << s.name;
    float largest = 0.0f;
    for (size_t k = 0; k < s.vertices.size(); ++k) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(s.vertices[k])];
      EXPECT_GT(p.x() * side, 0.0f) << s.name << " moves a vertex on the other side";
      EXPECT_GT(p.y(), 20.0f) << s.name << " moves a vertex below the eyes";
      largest = std::max(largest, s.deltas[k].norm());
      if (s.deltas[k].norm() > 4.0f) {
        EXPECT_LT(s.deltas[k].y(), 0.0f) << s.name << ": a lid vertex moving up";
      }
    }
    EXPECT_GT(largest, 8.0f) << s.name;
    EXPECT_LT(largest, 20.0f) << s.name;
  }
  EXPECT_EQ(lids, 2);
}

// MakeHuman's eyebrows-*-up targets become the brow raises: each lifts only its own side,
// above the eyes, upwards, by a few millimetres.
TEST(MakeHumanHead, TheBrowShapesLiftEachBrowUpwards) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const std::vector<head::Shape> shapes = head::read_shapes(kSource / "assets/head/shapes.json", mesh.vertex_count());
  int brows = 0;
  for (const head::Shape& s : shapes) {
    if (!s.name.starts_with("brow_raise_")) continue;
    ++brows;
    const float side = s.name == "brow_raise_left" ? 1.0f : -1.0f;
    float largest = 0.0f;
    for (size_t k = 0; k < s.vertices.size(); ++k) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(s.vertices[k])];
      EXPECT_GE(p.x() * side, 0.0f) << s.name << " moves a vertex on the other side";
      EXPECT_GT(p.y(), 20.0f) << s.name << " moves a vertex below the eyes";
      EXPECT_GE(s.deltas[k].y(), 0.0f) << s.name << ": a brow vertex moving down";
      largest = std::max(largest, s.deltas[k].norm());
    }
    EXPECT_GT(largest, 3.0f) << s.name;
    EXPECT_LT(largest, 10.0f) << s.name;
  }
  EXPECT_EQ(brows, 2);
}


// Issue 32: the shipped head wears MakeHuman's brows and lashes, and they follow the skin:
// every one of their vertices is a follower, the brow shapes lift each brow (and only its
// side's), the lid shapes bring the upper lashes down with the lid.
TEST(MakeHumanHead, TheBrowsAndLashesFollowTheBrowAndLidShapes) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const std::vector<head::Shape> shapes = head::read_shapes(kSource / "assets/head/shapes.json", mesh.vertex_count());
  const std::vector<head::Follower> followers =
      head::read_followers(kSource / "assets/head/followers.json", mesh.vertex_count());
  std::vector<char> follows(static_cast<size_t>(mesh.vertex_count()), 0);
  for (const head::Follower& f : followers) follows[static_cast<size_t>(f.vertex)] = 1;
  std::map<std::string, std::set<int>> part;
  const std::vector<int> offsets = mesh.face_offsets();
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int k = offsets[f]; k < offsets[f + 1]; ++k)
      part[mesh.groups[static_cast<size_t>(mesh.face_group[static_cast<size_t>(f)])]].insert(
          mesh.face_vertices[static_cast<size_t>(k)]);
  for (const char* group : {"eyebrows", "eyelashes", "palate"}) ASSERT_TRUE(part.count(group)) << "no " << group;
  for (const char* group : {"eyebrows", "eyelashes"})
    for (int v : part[group]) ASSERT_TRUE(follows[static_cast<size_t>(v)]) << group << " vertex " << v << " follows nothing";
  // The largest upward (or, `down`, downward) move of the group's vertices on one side
  // above `min_y`, in mm.
  auto largest = [&](const std::string& shape, const std::string& group, float side, float min_y, bool down) {
    std::map<int, Eigen::Vector3f> delta;
    for (const head::Shape& s : shapes)
      if (s.name == shape)
        for (size_t k = 0; k < s.vertices.size(); ++k) delta[s.vertices[k]] = s.deltas[k];
    float most = 0.0f;
    for (int v : part[group]) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(v)];
      if (p.x() * side <= 0.0f || p.y() < min_y) continue;
      if (const auto it = delta.find(v); it != delta.end()) most = std::max(most, down ? -it->second.y() : it->second.y());
    }
    return most;
  };
  for (const float side : {1.0f, -1.0f}) {
    const std::string name = side > 0 ? "left" : "right", other = side > 0 ? "right" : "left";
    // MakeHuman's brow targets lift the skin under the brow by 3-10 mm.
    EXPECT_GT(largest("brow_raise_" + name, "eyebrows", side, 0.0f, false), 3.0f) << name << " brow";
    EXPECT_EQ(largest("brow_raise_" + other, "eyebrows", side, 0.0f, false), 0.0f)
        << "the " << other << " brow's shape moves the " << name << " brow";
    // The upper lashes (above the eye's centre, 66 mm above the mouth) ride the closing lid
    // down by most of its 10 mm travel.
    EXPECT_GT(largest("blink_" + name, "eyelashes", side, 66.0f, true), 6.0f) << name << " upper lashes";
  }
}

// Issue 32: a plane cut through hm08's neck leaves the trapezius' faces as spikes either
// side of it. The lowest 3 cm of the shipped skin lie in the neck's column.
TEST(MakeHumanHead, TheNeckEndsInItsOwnColumnWithoutShoulderSpikes) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const int skin = mesh.group_index("skin");
  const std::vector<int> offsets = mesh.face_offsets();
  float lowest = 1e30f;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == skin)
      for (int k = offsets[f]; k < offsets[f + 1]; ++k)
        lowest = std::min(lowest, mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])].y());
  int low = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.face_group[static_cast<size_t>(f)] != skin) continue;
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
      const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(mesh.face_vertices[static_cast<size_t>(k)])];
      if (p.y() > lowest + 30.0f) continue;
      ++low;
      EXPECT_LT(std::abs(p.x()), 50.0f) << "a skin vertex at the neck's cut reaches out to x = " << p.x() << " mm";
    }
  }
  EXPECT_GT(low, 20);
}

// The lips' colour covers the vermilion (the midline lip markers' vertices fully) and
// nothing of the nose, chin or cheeks.
TEST(MakeHumanHead, TheLipRegionIsTheVermilion) {
  const head::Mesh mesh = head::read_obj(kSource / "assets/head/head.obj");
  const head::Region lips = lip_region(mesh);
  ASSERT_FALSE(lips.vertices.empty());
  auto share_near = [&](const Eigen::Vector3f& p) {
    int best = -1;
    for (int v = 0; v < mesh.vertex_count(); ++v)
      if (best < 0 || (mesh.positions[static_cast<size_t>(v)] - p).squaredNorm() <
                          (mesh.positions[static_cast<size_t>(best)] - p).squaredNorm())
        best = v;
    for (size_t k = 0; k < lips.vertices.size(); ++k)
      if (lips.vertices[k] == best) return lips.weights[k];
    return 0.0f;
  };
  EXPECT_FLOAT_EQ(share_near({0.0f, 5.2f, 2.05f}), 1.0f);   // lip_upper of binding.toml
  EXPECT_FLOAT_EQ(share_near({0.0f, -5.3f, -2.07f}), 1.0f); // lip_lower
  EXPECT_FLOAT_EQ(share_near({0.0f, 20.0f, 5.0f}), 0.0f);   // the philtrum below the nose
  EXPECT_FLOAT_EQ(share_near({0.0f, -22.0f, -2.0f}), 0.0f); // the chin
  for (size_t k = 0; k < lips.vertices.size(); ++k) {
    const Eigen::Vector3f& p = mesh.positions[static_cast<size_t>(lips.vertices[k])];
    EXPECT_LT(std::abs(p.x()), 32.0f);
    EXPECT_LT(p.y(), 16.0f);
    EXPECT_GT(p.y(), -18.0f);
  }
}

// A proxy's .mhclo with a damaged fitting line: the error names the file and the line, and
// what a line must be (a user's own MakeHuman folder, `head make --source`).
TEST(MakeHumanHead, ADamagedProxyFittingIsAnErrorNamingItsLine) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  testing::TempDir dir;
  const fs::path source = data / "makehuman", copy = dir.path() / "makehuman";
  fs::create_directories(copy / "proxies" / "eyebrow001");
  for (const auto& entry : fs::directory_iterator(source))
    if (entry.path().filename() != "proxies") fs::create_symlink(entry.path(), copy / entry.path().filename());
  for (const auto& entry : fs::directory_iterator(source / "proxies"))
    if (entry.path().filename() != "eyebrow001") fs::create_symlink(entry.path(), copy / "proxies" / entry.path().filename());
  fs::create_symlink(source / "proxies/eyebrow001/eyebrow001.obj", copy / "proxies/eyebrow001/eyebrow001.obj");
  std::string text = read_bytes(source / "proxies/eyebrow001/eyebrow001.mhclo");
  const size_t verts = text.find("verts 0\n");
  ASSERT_NE(verts, std::string::npos);
  const size_t first = verts + 8, end = text.find('\n', first);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(first), '\n'));
  for (const char* damage : {" 6951  6934 0.5 0.5", " 6951  6934  1e99 0.6 0.3 0.1 0 0 0", " 6951 6934 6933 nan 0.3 0.1 0 0 0"}) {
    std::string bad = text;
    bad.replace(first, end - first, damage);
    std::ofstream(copy / "proxies/eyebrow001/eyebrow001.mhclo") << bad;
    const std::string message = testing::error_message(
        [&] { import_makehuman_head(copy, kSource / "assets/makehuman/binding.toml"); });
    EXPECT_NE(message.find("eyebrow001.mhclo:" + std::to_string(line)), std::string::npos) << damage << ": " << message;
  }
}

TEST(MakeHumanHead, AFolderWithoutTheHelpersIsAClearError) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "base.obj") << "v 0 7 0\nv 1 7 0\nv 0 8 0\ng body\nf 1 2 3\n";
  const std::string message = testing::error_message([&] { makehuman_head_region(dir.path()); });
  EXPECT_NE(message.find("base.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("no group \"helper-l-eye\""), std::string::npos) << message;
}

}  // namespace
}  // namespace speechface::rig
