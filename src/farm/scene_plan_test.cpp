#include "farm/scene_plan.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/file.h"
#include "testing.h"

namespace speechface::farm {
namespace {
namespace fs = std::filesystem;

void write_exr(const fs::path& path) {
  const std::vector<float> pixels(4 * 3 * 4, 0.5f);
  auto out = OIIO::ImageOutput::create("openexr");
  ASSERT_TRUE(out && out->open(path.string(), OIIO::ImageSpec(4, 3, 4, OIIO::TypeDesc::HALF)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  out->close();
}

// A scene of frames 0-5 (a constant face: no animation to make) rendering into DIR/frames.
fs::path still_scene(const fs::path& dir) {
  const fs::path scene = dir / "it's a scene.toml";
  std::ofstream(scene) << "[output]\nfolder = \"frames\"\nlast_frame = 5\n[head]\nrig = \"head.obj\"\n";
  return scene;
}

// A re-run plans only what is missing or unreadable, and removes the unreadable frames so
// the chunks' --resume renders them again; with every frame there, nothing to submit.
TEST(FarmPlan, ARerunPlansTheMissingAndUnreadableFramesAndRemovesTheUnreadable) {
  testing::TempDir dir;
  const fs::path scene = still_scene(dir.path());
  const fs::path out = dir.path() / "frames";
  fs::create_directories(out);
  write_exr(out / "frame_0000.exr");
  write_exr(out / "frame_0001.exr");
  std::ofstream(out / "frame_0003.exr") << "not an exr";
  bool prepared = false;
  SlurmOptions options{.scene = scene, .chunk = 2, .executable = "/opt/speechface"};
  options.prepared = [&](const scene::Scene&, const production::PreparedScene& p) {
    prepared = true;
    EXPECT_FALSE(p.animated || p.solved_shapes) << "a still has nothing to make";
  };
  const SlurmPlan plan = plan_slurm(options);
  EXPECT_TRUE(prepared);
  EXPECT_EQ(plan.status.present, (std::vector<int>{0, 1}));
  EXPECT_EQ(plan.status.unreadable, (std::vector<int>{3}));
  EXPECT_EQ(plan.todo, (std::vector<int>{2, 3, 4, 5}));
  EXPECT_EQ(plan.job.chunks, (std::vector<FrameRange>{{2, 3}, {4, 5}}));
  EXPECT_FALSE(fs::exists(out / "frame_0003.exr")) << "the unreadable frame is removed before the chunks run";
  EXPECT_TRUE(fs::exists(out / "frame_0001.exr"));
  EXPECT_EQ(plan.job.out, fs::absolute(out).lexically_normal());
  EXPECT_EQ(plan.job.scene, fs::absolute(scene).lexically_normal());
  EXPECT_EQ(plan.folder, plan.job.out / "farm");
  const std::string script = read_file(plan.render_script(), "the script");
  EXPECT_NE(script.find("ranges=( 2-3 4-5 )"), std::string::npos) << script;
  EXPECT_NE(script.find("'/opt/speechface' render"), std::string::npos) << script;
  EXPECT_TRUE(fs::exists(plan.final_script()));
  EXPECT_TRUE(fs::exists(plan.openjd()));
  EXPECT_TRUE(fs::is_directory(out / kLogFolder));
  const Plan written = read_plan(plan.folder / kPlanFile);
  EXPECT_EQ(written.frames, (FrameRange{0, 5}));
  EXPECT_EQ(written.pattern, "frame_{:04d}.exr");

  for (const int f : plan.todo) write_exr(out / ("frame_000" + std::to_string(f) + ".exr"));
  fs::remove(plan.render_script());
  const SlurmPlan done = plan_slurm(options);
  EXPECT_TRUE(done.job.chunks.empty());
  EXPECT_TRUE(done.todo.empty());
  EXPECT_FALSE(fs::exists(done.render_script())) << "no chunks: no array script";
  EXPECT_TRUE(fs::exists(done.openjd()));
}

// Every value that goes into a script is checked before anything is made.
TEST(FarmPlan, ABadOutputFolderIsRefusedBeforeAnythingIsMade) {
  testing::TempDir dir;
  const fs::path out = dir.path() / "out\nx";
  const std::string message =
      testing::error_message([&] { plan_slurm({.scene = still_scene(dir.path()), .out = out}); });
  EXPECT_NE(message.find("the output folder"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(testing::error_message([&] { plan_slurm({.scene = still_scene(dir.path()), .partition = "a;id"}); })
                .find("--partition"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "frames"));
}

// `farm status`: the scene's frames, else the plan farm slurm left, and --frames over both.
TEST(FarmPlan, ExpectedFramesComeFromTheSceneThePlanOrFrames) {
  testing::TempDir dir;
  const fs::path scene = still_scene(dir.path());
  const fs::path out = dir.path() / "out";
  EXPECT_EQ(expected_frames(out, scene, "").frames, (FrameRange{0, 5}));
  EXPECT_EQ(expected_frames(out, scene, "2-3").frames, (FrameRange{2, 3}));
  const ExpectedFrames given = expected_frames(out, "", "7");
  EXPECT_EQ(given.frames, (FrameRange{7, 7}));
  EXPECT_EQ(given.pattern, "frame_{:04d}.exr");
  const std::string message = testing::error_message([&] { expected_frames(out, "", ""); });
  EXPECT_NE(message.find("plan.json is missing"), std::string::npos) << message;
  fs::create_directories(out / "farm");
  std::ofstream(out / "farm" / kPlanFile) << plan_json("shot_{:05d}.exr", {3, 9});
  const ExpectedFrames planned = expected_frames(out, "", "");
  EXPECT_EQ(planned.frames, (FrameRange{3, 9}));
  EXPECT_EQ(planned.pattern, "shot_{:05d}.exr");
  EXPECT_EQ(expected_frames(out, "", "4-5").pattern, "frame_{:04d}.exr") << "--frames alone: the default names";
}

TEST(FarmPlan, RunsTextJoinsContiguousFrames) {
  EXPECT_EQ(runs_text({}), "none");
  EXPECT_EQ(runs_text({7}), "7");
  EXPECT_EQ(runs_text({0, 1, 2, 3, 7, 9, 10}), "0-3, 7, 9-10");
}

}  // namespace
}  // namespace speechface::farm
