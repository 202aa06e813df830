#include "retarget/retarget.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <fstream>

#include "arkit/arkit_head.h"
#include "character/character.h"
#include "core/error.h"
#include "core/shape_names.h"
#include "testing.h"

namespace speechface::retarget {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;

// The method's face opening and closing the mouth: the first two components swept through
// their ranges (what speech does to the shipped model), solved on the shipped head.
const arkit::ArkitTrack& speech_like_track(std::vector<double>* lip_gap = nullptr) {
  static std::vector<double> gaps;
  static const arkit::ArkitTrack track = [] {
    const arkit::ArkitHead head = arkit::load_arkit_head(kSource / "assets/head");
    scene::Animation a;
    a.components = head.rig.components;
    a.has_jaw = false;
    for (int i = 0; i < 60; ++i) {
      scene::FaceState f;
      f.weights.assign(static_cast<size_t>(a.components), 0.0f);
      for (int q = 0; q < a.components; ++q) {
        const double s = std::sin(0.21 * i * (q + 1) + q);
        f.weights[static_cast<size_t>(q)] = static_cast<float>(0.7 * (s > 0 ? s * head.rig.weight_max[q] : -s * head.rig.weight_min[q]));
      }
      a.frames.push_back(f);
    }
    const arkit::ArkitTrack t = arkit::solve_arkit(head, a);
    for (const scene::FaceState& f : a.frames) {
      const std::vector<Eigen::Vector3f> p = arkit::method_face(head.rig, f, false);
      gaps.push_back((arkit::marker_position(head.markers[0], p) - arkit::marker_position(head.markers[1], p)).norm());
    }
    return t;
  }();
  if (lip_gap) *lip_gap = gaps;
  return track;
}

TEST(Retarget, TheFaceCapHeadGetsItsMorphTargetsAnimatedByName) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const fs::path rig = data / "arkit/facecap/FaceCapHeadGeneric.fbx";
  testing::TempDir dir;
  const RetargetReport report = retarget_file(rig, speech_like_track(), {}, dir.path() / "out.glb");
  EXPECT_EQ(report.driven.size(), 52u);  // Face Cap's eyeBlink_L spelling, all matched
  EXPECT_TRUE(report.not_driven.empty());
  EXPECT_EQ(report.meshes, 1);
  // An independent reader (assimp) finds the animation's morph channel.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((dir.path() / "out.glb").string(), 0);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1u);
  EXPECT_EQ(scene->mAnimations[0]->mNumMorphMeshChannels, 1u);
  EXPECT_EQ(scene->mAnimations[0]->mMorphMeshChannels[0]->mNumKeys, 60u);
}

// The character's lip opening (its lip mid vertices found from its own mouthClose shape)
// follows the method's on a sweep of the first two components through their ranges (not
// speech: the demo sentence's measure is FaceCapSpeaksTheDemoSentence... below). 0.879 on Face
// Cap (the default head re-made from its own weights: 0.980); the bound catches a regression.
TEST(Retarget, TheCharactersLipsFollowTheMethodsLips) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((data / "arkit/facecap/FaceCapHeadGeneric.fbx").string(), 0);
  ASSERT_TRUE(scene);
  const aiMesh* head = nullptr;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    if (scene->mMeshes[m]->mNumAnimMeshes > 0) head = scene->mMeshes[m];
  ASSERT_TRUE(head);
  std::vector<std::string> canonical;
  int close = -1;
  for (unsigned a = 0; a < head->mNumAnimMeshes; ++a) {
    canonical.push_back(canonical_shape_name(head->mAnimMeshes[a]->mName.C_Str()).value_or(""));
    if (canonical.back() == "mouthClose") close = static_cast<int>(a);
  }
  ASSERT_GE(close, 0);
  // The lip middles: the vertices mouthClose moves furthest down (upper lip) and up (lower).
  unsigned upper = 0, lower = 0;
  float down = 0, up = 0;
  for (unsigned v = 0; v < head->mNumVertices; ++v) {
    const float dy = head->mAnimMeshes[close]->mVertices[v].y - head->mVertices[v].y;
    if (dy < down) down = dy, upper = v;
    if (dy > up) up = dy, lower = v;
  }
  std::vector<double> method_gap;
  const arkit::ArkitTrack& track = speech_like_track(&method_gap);
  std::vector<double> rig_gap;
  for (const arkit::ArkitFrame& f : track.frames) {
    aiVector3D pu = head->mVertices[upper], pl = head->mVertices[lower];
    for (unsigned a = 0; a < head->mNumAnimMeshes; ++a) {
      const auto& names = arkit_shape_names();
      const auto it = std::find(names.begin(), names.end(), canonical[a]);
      if (it == names.end()) continue;
      const float w = f.arkit[static_cast<size_t>(it - names.begin())];
      pu += w * (head->mAnimMeshes[a]->mVertices[upper] - head->mVertices[upper]);
      pl += w * (head->mAnimMeshes[a]->mVertices[lower] - head->mVertices[lower]);
    }
    rig_gap.push_back((pu - pl).Length());
  }
  const double r = testing::pearson(method_gap, rig_gap);
  const arkit::ArkitHead own = arkit::load_arkit_head(kSource / "assets/head");
  std::vector<double> own_gap;
  for (const arkit::ArkitFrame& f : track.frames) {
    const std::vector<Eigen::Vector3f> p = arkit::arkit_face(own, f);
    own_gap.push_back((arkit::marker_position(own.markers[0], p) - arkit::marker_position(own.markers[1], p)).norm());
  }
  std::printf("lip opening vs the method's face: Face Cap r = %.3f, the default head from its ARKit weights r = %.3f\n", r,
              testing::pearson(method_gap, own_gap));
  EXPECT_GE(r, 0.85);
  EXPECT_GE(testing::pearson(method_gap, own_gap), 0.95);
}

// A skinned jaw turns by jawOpen x character::kJawOpenRadians when an animation gives shapes
// alone: the angle the ARKit solve maps a jaw angle to jawOpen with (measured on the shipped
// head's hm08 jawOpen), so the jaw a track was solved from is the jaw the bone turns.
TEST(Retarget, ASkinnedJawTurnsAsFarAsTheSolveMeasuresJawOpen) {
  const arkit::ArkitHead head = arkit::load_arkit_head(kSource / "assets/head");
  EXPECT_NEAR(head.jaw_open_radians, character::kJawOpenRadians, 0.005f)
      << "re-measure character::kJawOpenRadians (character/character.h)";
}

// A rig whose jaw is a bone (no jawOpen target) gets a rotation channel on that bone, the
// turn the renderer gives it (jawOpen x character::kJawOpenRadians about the rig's x axis);
// an independent reader (assimp) finds it by the bone's name. A rig with a jawOpen target
// gets none (the target opens the jaw).
TEST(Retarget, ASkinnedJawGetsARotationChannelOnItsBone) {
  testing::TempDir dir;
  arkit::ArkitTrack track;
  const size_t jaw_open = static_cast<size_t>(
      std::find(arkit_shape_names().begin(), arkit_shape_names().end(), "jawOpen") - arkit_shape_names().begin());
  for (int i = 0; i <= 10; ++i) {
    arkit::ArkitFrame f;
    f.arkit[jaw_open] = 0.1f * static_cast<float>(i);
    track.frames.push_back(f);
  }
  const fs::path out = dir.path() / "out.glb";
  const RetargetReport report = retarget_file(testing::write_skinned_jaw_gltf(dir.path(), "mouthFunnel"), track, {}, out);
  EXPECT_NE(std::find(report.driven.begin(), report.driven.end(), "jawOpen -> jaw bone Jaw"), report.driven.end());
  EXPECT_EQ(std::find(report.missing.begin(), report.missing.end(), "jawOpen"), report.missing.end());
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(out.string(), 0);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const aiNodeAnim* jaw = nullptr;
  for (unsigned c = 0; c < scene->mAnimations[0]->mNumChannels; ++c)
    if (std::string(scene->mAnimations[0]->mChannels[c]->mNodeName.C_Str()) == "Jaw") jaw = scene->mAnimations[0]->mChannels[c];
  ASSERT_NE(jaw, nullptr) << "no channel on the jaw bone";
  ASSERT_EQ(jaw->mNumRotationKeys, 11u);
  // The bone's parents are unrotated: its rotation is the turn itself, about +x (chin down).
  const aiQuaternion first = jaw->mRotationKeys[0].mValue, last = jaw->mRotationKeys[10].mValue;
  EXPECT_NEAR(first.w, 1.0f, 1e-5f);
  EXPECT_NEAR(2.0f * std::atan2(last.x, last.w), character::kJawOpenRadians, 1e-4f);
  EXPECT_NEAR(last.y, 0.0f, 1e-6f);
  EXPECT_NEAR(last.z, 0.0f, 1e-6f);

  const RetargetReport shaped = retarget_file(testing::write_skinned_jaw_gltf(dir.path(), "jawOpen"), track, {}, out);
  EXPECT_NE(std::find(shaped.driven.begin(), shaped.driven.end(), "jawOpen"), shaped.driven.end());
  const aiScene* again = importer.ReadFile(out.string(), 0);
  ASSERT_TRUE(again) << importer.GetErrorString();
  for (unsigned c = 0; c < again->mAnimations[0]->mNumChannels; ++c)
    EXPECT_NE(std::string(again->mAnimations[0]->mChannels[c]->mNodeName.C_Str()), "Jaw") << "the jawOpen target opens it";
}

TEST(Retarget, ARigWithoutMorphTargetsIsRefusedAndNothingIsWritten) {
  testing::TempDir dir;
  const std::string e = testing::error_message(
      [&] { retarget_file(kSource / "assets/head/head.obj", speech_like_track(), {}, dir.path() / "out.glb"); });
  EXPECT_NE(e.find("head.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("no morph targets"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir.path() / "out.glb"));
}

TEST(Retarget, AMalformedGlbGetsAClearError) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "broken.glb", std::ios::binary) << "glTF\x02\0\0\0garbage";
  const std::string e =
      testing::error_message([&] { retarget_file(dir.path() / "broken.glb", speech_like_track(), {}, dir.path() / "out.glb"); });
  EXPECT_NE(e.find("broken.glb"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir.path() / "out.glb"));
}

// `retarget` without --names: an empty path reads as no map, not as a missing file.
TEST(Retarget, AnEmptyNameMapPathIsNoMap) { EXPECT_TRUE(read_name_map("").empty()); }

// Targets with names nobody knows: the error lists them; a name map makes them speak.
TEST(Retarget, UnknownNamesAreListedAndANameMapDrivesThem) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  testing::TempDir dir;
  const std::string bytes = retarget_glb(data / "arkit/facecap/FaceCapHeadGeneric.fbx", speech_like_track(), {});
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  std::string err, warn;
  ASSERT_TRUE(gltf.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size())))
      << err;
  tinygltf::Value::Array renamed;
  for (size_t i = 0; i < 52; ++i) renamed.emplace_back("shape" + std::to_string(i));
  for (tinygltf::Mesh& m : model.meshes)
    if (!m.primitives.empty() && !m.primitives[0].targets.empty())
      m.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(renamed)}});
  model.animations.clear();
  ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, (dir.path() / "odd.glb").string(), true, true, false, true));
  const std::string e = testing::error_message([&] { retarget_glb(dir.path() / "odd.glb", speech_like_track(), {}); });
  EXPECT_NE(e.find("none of its morph targets"), std::string::npos) << e;
  EXPECT_NE(e.find("shape17"), std::string::npos) << e;
  std::ofstream(dir.path() / "map.json") << R"({"shape17": "jawOpen", "shape3": "eyeBlink_L"})";
  RetargetReport report;
  retarget_glb(dir.path() / "odd.glb", speech_like_track(), read_name_map(dir.path() / "map.json"), &report);
  EXPECT_EQ(report.driven.size(), 2u);
  EXPECT_EQ(report.not_driven.size(), 50u);
  EXPECT_FALSE(report.missing.empty());  // the mouth shapes the track moves and the rig lacks
}

}  // namespace
}  // namespace speechface::retarget
