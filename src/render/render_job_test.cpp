#include "render/render_job.h"

#include <gtest/gtest.h>

#include <fstream>

#include "render/exr.h"
#include "scene/scene_file.h"
#include "testing.h"
#include "vk/context.h"

namespace speechface::render {
namespace {

// `render --frames --out --resume`: what is not given stays the scene's.
TEST(RenderJobOptions, TheCommandLineOverridesOnlyWhatItGives) {
  const RenderJobOptions none = render_job_options("", "", false);
  EXPECT_FALSE(none.first_frame || none.last_frame || none.out || none.resume);
  const RenderJobOptions range = render_job_options("3-7", "out/x", true);
  EXPECT_EQ(range.first_frame, 3);
  EXPECT_EQ(range.last_frame, 7);
  EXPECT_EQ(range.out, std::filesystem::path("out/x"));
  EXPECT_TRUE(range.resume);
  const RenderJobOptions one = render_job_options("12", "", false);
  EXPECT_EQ(one.first_frame, 12);
  EXPECT_EQ(one.last_frame, 12);
  EXPECT_NE(testing::error_message([] { render_job_options("7-3", "", false); }).find("--frames"), std::string::npos);
}

// A user's character whose jaw is a bone (no jawOpen shape), rendered from a still whose
// [animation] gives ARKit shapes alone: its jaw turns by jawOpen x character::kJawOpenRadians
// about the bone, so the chin (below the mouth line) moves back in depth and the top of the
// face does not move. Without the bone read (the jaw left to shapes the rig lacks) the two
// renders would be the same.
TEST(RenderJob, ACharactersJawBoneTurnsAsItsJawOpenSays) {
  std::string why;
  SPEECHFACE_REQUIRE(testing::try_create<vk::Context>(&why), "no Vulkan device: " << why);
  testing::TempDir dir;
  const std::filesystem::path rig = testing::write_skinned_jaw_gltf(dir.path(), "mouthFunnel");
  auto depth_of = [&](double jaw_open) {
    const std::filesystem::path scene_file = dir.path() / "still.toml";
    std::ofstream(scene_file) << "[output]\nfolder = \"frames\"\nwidth = 64\nheight = 64\naovs = [\"beauty\", \"Z\"]\n"
                              << "[camera]\nposition = [0, 0, 300]\ntarget = [0, 0, 0]\nfov = 20\n"
                              << "[head]\nrig = \"" << rig.filename().string() << "\"\n"
                              << "[animation]\nshapes = { jawOpen = " << jaw_open << " }\n"
                              << "[render]\nsubdivision = 0\nsamples = 1\n";
    RenderJobOptions options;
    options.quiet = true;
    run_render_job(scene::load_scene(scene_file), options);
    return read_image(dir.path() / "frames" / scene::frame_file_name(scene::OutputSettings{}.pattern, 0));
  };
  const Image shut = depth_of(0.0), open = depth_of(1.0);
  const int z = shut.channel_index("Z");
  // Column 32; the face spans rows ~10-54 (80 mm over the 106 mm of a 20 degree view at 300 mm).
  const double chin_shut = shut.at(32, 50, z), chin_open = open.at(32, 50, z);
  const double brow_shut = shut.at(32, 14, z), brow_open = open.at(32, 14, z);
  std::printf("chin depth %.2f -> %.2f mm, brow %.2f -> %.2f mm\n", chin_shut, chin_open, brow_shut, brow_open);
  EXPECT_GT(chin_shut, 0.0) << "the chin is not in the frame";
  EXPECT_NEAR(brow_open, brow_shut, 0.01) << "the upper face moved";
  EXPECT_GT(chin_open - chin_shut, 1.0) << "the jaw bone did not turn";
}

}  // namespace
}  // namespace speechface::render
