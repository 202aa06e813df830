#include "production/scene_job.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>

#include "audio/audio.h"
#include "head/rig_file.h"
#include "render/exr.h"
#include "scene/animation.h"
#include "testing.h"
#include "vk/context.h"

namespace speechface::production {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;

// A small audio-driven scene with the shipped model and the default head's rig, in DIR.
fs::path audio_scene(const fs::path& dir, const std::string& extra = "") {
  EXPECT_EQ(std::system(("espeak-ng -v en-us -w '" + (dir / "speech.wav").string() + "' 'Papa bought a map.'").c_str()), 0);
  const fs::path scene = dir / "scene.toml";
  std::ofstream(scene) << "[output]\nfolder = \"frames\"\nwidth = 48\nheight = 36\nfps = 25\naovs = [\"beauty\"]\n"
                       << "[camera]\nposition = [0, 20, 450]\ntarget = [0, 10, 0]\n"
                       << "[head]\nrig = \"" << (kSource / "assets/head/rig/rig.json").string() << "\"\n"
                       << "[animation]\naudio = \"speech.wav\"\nmodel = \"" << (kSource / "assets/model").string() << "\"\n"
                       << extra << "[render]\nsubdivision = 0\nsamples = 1\n";
  return scene;
}

TEST(Production, AnUnknownMethodIsRefusedAtItsLineWithASuggestion) {
  testing::TempDir dir;
  const fs::path scene = dir.path() / "bad.toml";
  std::ofstream(scene) << "[head]\nrig = \"x.obj\"\n[animation]\nfile = \"a.json\"\nmethod = \"psv-mgee\"\n";
  const std::string message = testing::error_message([&] { load_render_scene(scene); });
  EXPECT_NE(message.find("bad.toml:5:10: [animation] method:"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'psv-mge'?"), std::string::npos) << message;
  std::ofstream(scene) << "[head]\nrig = \"x.obj\"\n[animation]\nfile = \"a.json\"\nmethod = \"psv-mge\"\n";
  EXPECT_EQ(load_render_scene(scene).animation.method, "psv-mge");
}

// Made once beside the frames at the scene's fps, then reused; a scene without audio is left.
TEST(Production, AnAudioDrivenScenesAnimationIsMadeOnceBesideItsFrames) {
  testing::TempDir dir;
  scene::Scene scene = load_render_scene(audio_scene(dir.path(), "text = \"Papa bought a map.\"\n"));
  const fs::path folder = dir.path() / "frames";
  std::string warning = "stale";
  ASSERT_TRUE(animate_scene_audio(scene, folder, true, &warning));
  EXPECT_EQ(warning, "") << "the script matches";
  EXPECT_EQ(scene.animation.file, folder / "animation.json");
  const scene::Animation anim = scene::read_animation(scene.animation.file);
  EXPECT_EQ(anim.fps, 25.0);
  EXPECT_NEAR(anim.duration(), audio::duration_seconds(dir.path() / "speech.wav"), 0.05);
  const auto made = fs::last_write_time(scene.animation.file);
  scene::Scene again = load_render_scene(scene.file);
  EXPECT_FALSE(animate_scene_audio(again, folder, true)) << "reused";
  EXPECT_EQ(again.animation.file, folder / "animation.json");
  EXPECT_EQ(fs::last_write_time(again.animation.file), made);
  EXPECT_FALSE(solve_scene_shapes(again, folder, true)) << "the default head is no character";

  scene::Scene still;
  still.animation.file = "a.json";
  EXPECT_FALSE(animate_scene_audio(still, folder, false));
  EXPECT_EQ(still.animation.file, "a.json");
}

// A character's animation gets the ARKit shapes it moves by, solved on [head] arkit_head.
TEST(Production, ACharacterScenesShapesAreSolvedOnItsArkitHead) {
  testing::TempDir dir;
  const int components = head::read_rig(kSource / "assets/head/rig/rig.json").components;
  const fs::path anim = dir.path() / "rest.json";
  scene::write_animation_json(anim, scene::rest_animation(0.2, 25.0, components));
  scene::Scene scene;
  scene.file = dir.path() / "scene.toml";
  scene.head.rig = kSource / "assets/characters/facecap/FaceCapHeadGeneric.fbx";
  scene.animation.file = anim;
  const fs::path folder = dir.path() / "frames";
  const std::string message = testing::error_message([&] { solve_scene_shapes(scene, folder, false); });
  EXPECT_NE(message.find("is a character: name the head its ARKit shapes are solved on"), std::string::npos) << message;

  scene.head.arkit_head = kSource / "assets/head";
  ASSERT_TRUE(solve_scene_shapes(scene, folder, true));
  EXPECT_EQ(scene.animation.file, folder / "animation-shapes.json");
  const scene::Animation shaped = scene::read_animation(scene.animation.file);
  EXPECT_TRUE(shaped.has_shapes);
  EXPECT_EQ(shaped.frames.size(), scene::read_animation(anim).frames.size());
  scene.animation.file = anim;
  EXPECT_FALSE(solve_scene_shapes(scene, folder, true)) << "reused";
  EXPECT_EQ(scene.animation.file, folder / "animation-shapes.json");
  EXPECT_FALSE(solve_scene_shapes(scene, folder, false)) << "an animation with shapes is kept as it is";
}

// What `render SCENE` runs: the animation first (before_frames sees it made and no frame
// yet), one frame per 1/fps of speech, then --resume reuses everything.
TEST(Production, AnAudioDrivenSceneRendersItsSpeechFrameByFrame) {
  std::string why;
  std::unique_ptr<vk::Context> ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  ctx.reset();
  testing::TempDir dir;
  const scene::Scene scene = load_render_scene(audio_scene(dir.path()));
  const fs::path frames = dir.path() / "frames";
  render::RenderJobOptions job;
  job.quiet = true;
  bool called = false;
  const SceneRender r = render_scene(scene, job, [&](const scene::Scene& prepared, const PreparedScene& p) {
    called = true;
    EXPECT_TRUE(p.animated);
    EXPECT_EQ(prepared.animation.file, frames / "animation.json");
    EXPECT_TRUE(fs::exists(prepared.animation.file));
    EXPECT_FALSE(fs::exists(frames / "frame_0000.exr"));
  });
  EXPECT_TRUE(called);
  const double seconds = scene::read_animation(frames / "animation.json").duration();
  EXPECT_NEAR(r.result.rendered, seconds * 25.0, 1.5);
  EXPECT_TRUE(render::frame_is_complete(frames / "frame_0000.exr"));
  job.resume = true;
  const SceneRender again = render_scene(scene, job);
  EXPECT_FALSE(again.prepared.animated);
  EXPECT_EQ(again.result.rendered, 0);
  EXPECT_EQ(again.result.skipped, r.result.rendered);
}

}  // namespace
}  // namespace speechface::production
