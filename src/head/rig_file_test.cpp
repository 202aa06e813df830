#include "head/rig_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file.h"
#include "testing.h"

namespace speechface::head {
namespace {
namespace fs = std::filesystem;

// The shipped rig, copied and damaged one field at a time (issue 19's rig.json findings).
class RigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy(fs::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig", dir_.path() / "rig", fs::copy_options::recursive);
    std::ifstream in(dir_.path() / "rig/rig.json");
    original_ = nlohmann::json::parse(in);
  }
  std::string error_after(const std::function<void(nlohmann::json&)>& damage) {
    nlohmann::json j = original_;
    damage(j);
    std::ofstream(dir_.path() / "rig/rig.json") << j.dump();
    return testing::error_message([&] { read_rig(dir_.path() / "rig/rig.json"); });
  }
  testing::TempDir dir_;
  nlohmann::json original_;
};

TEST_F(RigFile, TheShippedRigReads) { EXPECT_EQ(error_after([](nlohmann::json&) {}), "(no error)"); }

TEST_F(RigFile, NonsenseIsRefusedNamingTheFileAndTheField) {
  struct Case {
    std::function<void(nlohmann::json&)> damage;
    const char* says;
  } cases[] = {
      {[](nlohmann::json& j) { j["units"] = "furlong"; }, "units \"furlong\""},
      {[](nlohmann::json& j) { j["parts"][0]["max_level"] = -1; }, "max_level must be in [0, 4]"},
      {[](nlohmann::json& j) { j["targets"][0]["vertices"][0] = 3.5; }, "target vertices: expected an integer"},
      {[](nlohmann::json& j) { j["weight_max"][0] = 1e39; }, "weight_max: expected finite numbers"},
      {[](nlohmann::json& j) { j["jaw"]["pivot"][1] = 1e39; }, "jaw pivot: expected finite numbers"},
      // A shared rig must not make the reader open files outside its folder (or a device).
      {[](nlohmann::json& j) { j["cage"] = "/dev/zero"; }, "\"cage\" must name a file in the rig's folder"},
      {[](nlohmann::json& j) { j["cage"] = "../head.obj"; }, "\"cage\" must name a file in the rig's folder"},
  };
  for (const Case& c : cases) {
    const std::string m = error_after(c.damage);
    EXPECT_NE(m.find("rig.json"), std::string::npos) << m;
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
  }
}

TEST_F(RigFile, AFolderGivenAsTheRigFileIsAClearError) {
  const std::string m = testing::error_message([&] { read_rig(dir_.path() / "rig"); });
  EXPECT_NE(m.find("it is a folder, expected a regular file"), std::string::npos) << m;
}

}  // namespace
}  // namespace speechface::head

namespace speechface::head {
namespace {
namespace fs = std::filesystem;

// The eyelid shapes travel head make -> shapes.json -> rig build -> rig.json unchanged.
TEST(RigShapes, TheShippedRigCarriesTheLidsOfItsHead) {
  const fs::path source = SPEECHFACE_SOURCE_DIR;
  const Rig rig = read_rig(source / "assets/head/rig/rig.json");
  const std::vector<Shape> head_shapes = read_shapes(source / "assets/head/shapes.json", rig.cage.vertex_count());
  ASSERT_EQ(rig.shapes.size(), head_shapes.size());
  for (size_t s = 0; s < rig.shapes.size(); ++s) {
    EXPECT_EQ(rig.shapes[s].name, head_shapes[s].name);
    EXPECT_EQ(rig.shapes[s].vertices, head_shapes[s].vertices);
  }
}

// Issue 32: `rig info` of the shipped rig lists the palate, brows and lashes, the cards
// unrefined, and its textures are files in the rig's folder.
TEST(RigShapes, TheShippedRigHasAPalateBrowsAndLashesWithTheirTextures) {
  const fs::path rig_json = fs::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig/rig.json";
  const Rig rig = read_rig(rig_json);
  for (const char* group : {"palate", "eyebrows", "eyelashes"}) EXPECT_GE(rig.cage.group_index(group), 0) << group;
  for (const RigPart& p : rig.parts)
    if (p.group == "eyebrows" || p.group == "eyelashes") {
      EXPECT_EQ(p.max_level, 0) << p.group;
    }
  for (const char* group : {"skin", "eyebrows", "eyelashes"}) {
    ASSERT_TRUE(rig.textures.count(group)) << "no texture for " << group;
    EXPECT_TRUE(fs::is_regular_file(rig_json.parent_path() / rig.textures.at(group))) << rig.textures.at(group);
  }
}

TEST(RigShapes, ATextureOutsideTheRigsFolderIsRefused) {
  testing::TempDir dir;
  fs::copy(fs::path(SPEECHFACE_SOURCE_DIR) / "assets/head/rig", dir.path() / "rig", fs::copy_options::recursive);
  std::string text = read_file(dir.path() / "rig/rig.json", "rig");
  const std::string from = "\"skin.png\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"../../etc/passwd\"");
  std::ofstream(dir.path() / "rig/rig.json") << text;
  try {
    read_rig(dir.path() / "rig/rig.json");
    FAIL() << "accepted a texture outside the rig's folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("must name a file in the rig's folder"), std::string::npos) << e.what();
  }
}

TEST(RigShapes, RoundTripAndRefusals) {
  testing::TempDir dir;
  Shape lid{"blink_left", {0, 2}, {Eigen::Vector3f(0, -1, 0), Eigen::Vector3f(0, -2, 0.5f)}};
  write_shapes(dir.path() / "shapes.json", {lid});
  const std::vector<Shape> back = read_shapes(dir.path() / "shapes.json", 3);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "blink_left");
  EXPECT_EQ(back[0].vertices, lid.vertices);
  EXPECT_FLOAT_EQ(back[0].deltas[1].z(), 0.5f);
  // A vertex beyond the mesh, a name twice: refused naming the file and the shape.
  std::string e = testing::error_message([&] { read_shapes(dir.path() / "shapes.json", 2); });
  EXPECT_NE(e.find("shapes.json"), std::string::npos) << e;
  EXPECT_NE(e.find("blink_left"), std::string::npos) << e;
  write_shapes(dir.path() / "twice.json", {lid, lid});
  e = testing::error_message([&] { read_shapes(dir.path() / "twice.json", 3); });
  EXPECT_NE(e.find("listed twice"), std::string::npos) << e;
}

}  // namespace
}  // namespace speechface::head
