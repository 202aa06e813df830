#include "farm/farm.h"

#include <gtest/gtest.h>

#include <fstream>

#include <OpenImageIO/imageio.h>
#include "testing.h"

namespace speechface::farm {
namespace {
namespace fs = std::filesystem;

TEST(Farm, SplitsRangesAndChunksOnlyWhatIsGiven) {
  EXPECT_EQ(split_frames(0, 9, 4), (std::vector<FrameRange>{{0, 3}, {4, 7}, {8, 9}}));
  EXPECT_EQ(chunk_frames({0, 1, 2, 5, 6, 9}, 2), (std::vector<FrameRange>{{0, 1}, {2, 2}, {5, 6}, {9, 9}}));
  EXPECT_EQ(to_string({3, 7}), "3-7");
  EXPECT_THROW(split_frames(0, 9, 0), Error);
}

FarmJob job() {
  FarmJob j;
  j.executable = "/opt/speech face/speechface";
  j.scene = "/scenes/it's.toml";
  j.out = "/farm/out";
  j.chunks = {{0, 24}, {25, 49}, {50, 60}};
  j.first = 0;
  j.last = 60;
  j.partition = "render";
  return j;
}

TEST(Farm, TheArrayScriptRunsOneResumingRenderPerChunkWithRequeue) {
  const std::string s = sbatch_array_script(job());
  EXPECT_NE(s.find("#SBATCH --array=0-2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --requeue\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --partition=render\n"), std::string::npos) << s;
  EXPECT_NE(s.find("ranges=( 0-24 25-49 50-60 )"), std::string::npos) << s;
  // Paths with spaces and quotes reach bash as single words.
  EXPECT_NE(s.find("exec '/opt/speech face/speechface' render '/scenes/it'\\''s.toml' --frames \"$range\" --resume --out "
                   "'/farm/out'"),
            std::string::npos)
      << s;
  const std::string f = sbatch_final_script(job(), "/a/speech.wav");
  EXPECT_NE(f.find("farm status '/farm/out' --scene '/scenes/it'\\''s.toml' --frames 0-60"), std::string::npos) << f;
  EXPECT_NE(f.find("preview.mp4"), std::string::npos);
  EXPECT_NE(f.find("'/a/speech.wav'"), std::string::npos);
}

TEST(Farm, TheOpenJobDescriptionHasAContiguousChunkedFrameParameter) {
  const std::string t = openjd_template(job(), 25);
  EXPECT_NE(t.find("specificationVersion: 'jobtemplate-2023-09'"), std::string::npos);
  EXPECT_NE(t.find("type: CHUNK[INT]"), std::string::npos);
  EXPECT_NE(t.find("range: \"0-60\""), std::string::npos);
  EXPECT_NE(t.find("defaultTaskCount: 25"), std::string::npos);
  EXPECT_NE(t.find("rangeConstraint: CONTIGUOUS"), std::string::npos);
  EXPECT_NE(t.find("'{{Task.Param.Frames}}', '--resume'"), std::string::npos) << t;
}

TEST(Farm, ScanFindsPresentMissingAndUnreadableFrames) {
  testing::TempDir dir;
  const std::vector<float> pixels(4 * 3 * 4, 0.5f);
  for (const char* name : {"frame_0000.exr", "frame_0002.exr"}) {
    auto out = OIIO::ImageOutput::create("openexr");
    ASSERT_TRUE(out && out->open((dir.path() / name).string(), OIIO::ImageSpec(4, 3, 4, OIIO::TypeDesc::HALF)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    out->close();
  }
  std::ofstream(dir.path() / "frame_0003.exr") << "not an exr";
  {
    // A truncated EXR: its first half.
    std::ifstream in(dir.path() / "frame_0002.exr", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir.path() / "frame_0004.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const FrameStatus s = scan_frames(dir.path(), "frame_{:04d}.exr", 0, 5);
  EXPECT_EQ(s.present, (std::vector<int>{0, 2}));
  EXPECT_EQ(s.missing, (std::vector<int>{1, 5}));
  EXPECT_EQ(s.unreadable, (std::vector<int>{3, 4}));
  EXPECT_FALSE(s.complete());
}

TEST(Farm, SceneFramesFollowTheAnimationLengthAsRenderDoes) {
  scene::Scene sc;
  sc.output.fps = 25;
  sc.output.first_frame = 0;
  sc.output.last_frame = -1;
  EXPECT_EQ(scene_frames(sc, 8.0), (FrameRange{0, 199}));
  EXPECT_EQ(scene_frames(sc, 0.0), (FrameRange{0, 0}));
  sc.output.last_frame = 9;
  EXPECT_EQ(scene_frames(sc, 8.0), (FrameRange{0, 9}));
}

}  // namespace
}  // namespace speechface::farm
