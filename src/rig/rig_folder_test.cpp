#include "rig/rig_folder.h"

#include <gtest/gtest.h>

#include "core/file.h"
#include "face/model_file.h"
#include "testing.h"

namespace speechface::rig {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;

// `rig build` on the shipped head and model: the rig folder self-contained (its texture
// copied in), the head's named shapes along; `rig info` says it.
TEST(RigFolder, TheShippedHeadIsRiggedIntoASelfContainedFolder) {
  testing::TempDir dir;
  RigFolderOptions o;
  o.mesh = kSource / "assets/head/head.obj";
  o.binding = kSource / "assets/head/binding.toml";
  o.model = kSource / "assets/model";
  o.out = dir.path() / "rig";
  o.textures = {"skin=" + (kSource / "assets/head/rig/skin.png").string()};
  const RigFolder made = build_rig_folder(o);
  const int components = face::read_face_model(o.model).pca.num_components();
  EXPECT_EQ(made.rig.components, components);
  EXPECT_EQ(made.report.jaw_degrees.size(), static_cast<size_t>(components));
  EXPECT_FALSE(made.rig.shapes.empty()) << "assets/head/shapes.json rides along";
  EXPECT_EQ(read_file(o.out / "skin.png", "t", kMaxImageFileBytes),
            read_file(kSource / "assets/head/rig/skin.png", "t", kMaxImageFileBytes));
  const head::Rig back = head::read_rig(o.out / "rig.json");
  EXPECT_EQ(back.textures.at("skin"), "skin.png");
  const std::string info = summarize_rig(back);
  EXPECT_EQ(info.rfind("cage: " + std::to_string(back.cage.vertex_count()) + " vertices", 0), 0u) << info;
  EXPECT_NE(info.find("components: " + std::to_string(components) + "\n"), std::string::npos) << info;
  EXPECT_NE(info.find(", texture skin.png\n"), std::string::npos) << info;
  EXPECT_NE(info.find("  PCA1: ["), std::string::npos) << info;
  EXPECT_NE(info.find("weighted vertices\n"), std::string::npos) << info;
  EXPECT_EQ(summarize_rig(o.out), info) << "the folder reads as its rig.json";
  EXPECT_EQ(summarize_rig(o.out / "rig.json"), info);

  o.textures = {"beard=x.png"};
  EXPECT_NE(testing::error_message([&] { build_rig_folder(o); }).find("has no group 'beard'"), std::string::npos);
  o.textures = {"skin"};
  EXPECT_NE(testing::error_message([&] { build_rig_folder(o); }).find("expected GROUP=FILE"), std::string::npos);
}

TEST(RigFolder, TheDefaultHeadIsMadeInEitherStyle) {
  testing::TempDir dir;
  DefaultHeadOptions o;
  o.style = "procedural";
  o.out = dir.path() / "procedural";
  const GeneratedHead made = make_default_head(o);
  EXPECT_GT(made.mesh.vertex_count(), 0);
  EXPECT_EQ(head::read_obj(o.out / "head.obj").vertex_count(), made.mesh.vertex_count());
  EXPECT_TRUE(fs::exists(o.out / "binding.toml"));
  o.style = "makehuman";
  o.source = dir.path() / "no-makehuman";
  EXPECT_NE(testing::error_message([&] { make_default_head(o); }).find("no-makehuman: not a folder"), std::string::npos);
}

}  // namespace
}  // namespace speechface::rig
