#include "farm/farm.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include <yaml-cpp/yaml.h>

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

// Read back by a real YAML parser (yaml-cpp), not searched for substrings: the template must
// parse, and its task must run exactly the render the sbatch script runs, whatever the paths
// hold (issue 33: "it's.toml" made invalid YAML while a substring test still passed).
TEST(Farm, TheOpenJobDescriptionParsesAsYamlWithTheSbatchArguments) {
  FarmJob j = job();
  j.out = "/farm/out dir/it's $(touch /tmp/pwned) `id` \"q\" #x: y";
  const YAML::Node t = YAML::Load(openjd_template(j, 25));
  EXPECT_EQ(t["specificationVersion"].as<std::string>(), "jobtemplate-2023-09");
  EXPECT_EQ(t["name"].as<std::string>(), "speechface");
  const YAML::Node frames = t["steps"][0]["parameterSpace"]["taskParameterDefinitions"][0];
  EXPECT_EQ(frames["type"].as<std::string>(), "CHUNK[INT]");
  EXPECT_EQ(frames["range"].as<std::string>(), "0-60");
  EXPECT_EQ(frames["chunks"]["defaultTaskCount"].as<int>(), 25);
  EXPECT_EQ(frames["chunks"]["rangeConstraint"].as<std::string>(), "CONTIGUOUS");
  const YAML::Node run = t["steps"][0]["script"]["actions"]["onRun"];
  EXPECT_EQ(run["command"].as<std::string>(), "/opt/speech face/speechface");
  std::vector<std::string> args;
  for (const YAML::Node& a : run["args"]) args.push_back(a.as<std::string>());
  EXPECT_EQ(args, (std::vector<std::string>{"render", "/scenes/it's.toml", "--frames", "{{Task.Param.Frames}}", "--resume",
                                            "--out", j.out.string()}));
}

// Issue 35: a newline in --out, --partition or the scene's folder ended an #SBATCH line and
// ran the rest as a command. Control characters are refused by name; every other character
// is quoted, and no #SBATCH line holds a path at all.
TEST(Farm, ScriptsAreDataNeverCode) {
  FarmJob j = job();
  j.out = "/farm/out dir/it's $(touch /tmp/pwned) `id`";
  const std::string s = sbatch_array_script(j);
  EXPECT_NE(s.find("--out '/farm/out dir/it'\\''s $(touch /tmp/pwned) `id`'\n"), std::string::npos) << s;
  std::istringstream lines(s + sbatch_final_script(j, "/a/speech.wav"));
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("#SBATCH", 0) == 0) {
      EXPECT_EQ(line.find("farm/out"), std::string::npos) << line;
      EXPECT_EQ(line.find("pwned"), std::string::npos) << line;
    }
  EXPECT_NE(s.find("#SBATCH --output=farm-logs/%x-%A_%a.log\n"), std::string::npos) << s;

  struct Case {
    std::function<void(FarmJob&)> spoil;
    const char* says;
  } cases[] = {
      {[](FarmJob& f) { f.out = "/farm/out\n#SBATCH --wrap=id"; }, "the output folder \"/farm/out\\x0a#SBATCH --wrap=id\" holds a control character"},
      {[](FarmJob& f) { f.scene = "/s/a\rb.toml"; }, "the scene's path"},
      {[](FarmJob& f) { f.executable = "/opt/sf\tx"; }, "the speechface executable's path"},
      {[](FarmJob& f) { f.partition = "render\nid"; }, "--partition \"render\\x0aid\": expected letters, digits"},
      {[](FarmJob& f) { f.partition = "a b"; }, "--partition \"a b\""},
      {[](FarmJob& f) { f.partition = "a;id"; }, "--partition \"a;id\""},
      {[](FarmJob& f) { f.name = "x$(id)"; }, "the job name"},
      {[](FarmJob& f) { f.out = "/farm/{{Task.Param.Frames}}"; }, "Open Job Description reads as a template expression"},
  };
  for (const Case& c : cases) {
    FarmJob bad = job();
    c.spoil(bad);
    for (const auto& make : std::vector<std::function<void()>>{[&] { sbatch_array_script(bad); },
                                                               [&] { sbatch_final_script(bad, ""); },
                                                               [&] { openjd_template(bad, 25); }}) {
      const std::string message = testing::error_message(make);
      EXPECT_NE(message.find(c.says), std::string::npos) << message;
    }
  }
  FarmJob partitions = job();
  partitions.partition = "gpu,cpu-2.big_x";
  EXPECT_NE(sbatch_array_script(partitions).find("#SBATCH --partition=gpu,cpu-2.big_x\n"), std::string::npos);
}

// Issue 35: `--chunk 1` over ten million frames wrote a 157 MB script.
TEST(Farm, TheNumberOfChunksIsBounded) {
  EXPECT_EQ(split_frames(0, kMaxChunks - 1, 1).size(), static_cast<std::size_t>(kMaxChunks));
  EXPECT_NE(testing::error_message([] { split_frames(0, scene::kMaxFrame, 1); }).find("raise --chunk"), std::string::npos);
  std::vector<int> every_other;
  for (int f = 0; f < 2 * kMaxChunks + 2; f += 2) every_other.push_back(f);
  EXPECT_NE(testing::error_message([&] { chunk_frames(every_other, 100); }).find("at most 10000 tasks"), std::string::npos);
}

// `farm status OUT` alone reads the plan `farm slurm` left (issue 33).
TEST(Farm, ThePlanRoundTripsAndABadOneIsNamed) {
  testing::TempDir dir;
  const fs::path plan = dir.path() / "plan.json";
  std::ofstream(plan) << plan_json("shot_{:05d}.exr", {3, 99});
  const Plan p = read_plan(plan);
  EXPECT_EQ(p.pattern, "shot_{:05d}.exr");
  EXPECT_EQ(p.frames, (FrameRange{3, 99}));
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {"{\"format\": \"x\"}", "speechface-farm-plan"},
           {R"({"format": "speechface-farm-plan", "pattern": "f_{}.exr", "first_frame": 0, "last_frame": 1e9})", "\"last_frame\""},
           {R"({"format": "speechface-farm-plan", "pattern": "../f_{}.exr", "first_frame": 0, "last_frame": 1})", "\"pattern\""},
           {"not json", "not valid JSON"}}) {
    std::ofstream(plan) << text;
    const std::string message = testing::error_message([&] { read_plan(plan); });
    EXPECT_NE(message.find(plan.string()), std::string::npos) << message;
    EXPECT_NE(message.find(says), std::string::npos) << message;
  }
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
