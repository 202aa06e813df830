#include "scene/scene_file.h"

#include <gtest/gtest.h>

#include "scene/animation.h"
#include "core/error.h"
#include "testing.h"

namespace speechface::scene {

namespace {
constexpr const char* kFull = R"(# a complete scene
[output]
folder = "frames"
pattern = "shot_{:05d}.exr"
width = 320
height = 180
fps = 30
first_frame = 2
last_frame = 9
aovs = ["beauty", "Z", "id"]
compression = "piz"

[camera]
position = [0, 20, 700]
target = [0, 10, 0]
focal_length = 85
sensor_height = 24

[[light]]
type = "directional"
direction = [-1, 1, 1]
colour = [1, 0.95, 0.9]
intensity = 2.5
shadow = true

[[light]]
type = "point"
position = [300, 100, 400]
intensity = 90000

[head]
rig = "rigs/head.rig"
[head.materials.skin]
base_colour = [0.8, 0.6, 0.5]
roughness = 0.45
subsurface = 0.6
wrap = 0.4
[head.materials.eyes]
eye = true
iris_colour = [0.3, 0.2, 0.1]

[animation]
weights = [1.0, -0.5]
jaw_degrees = 8

[render]
subdivision = 3
samples = 4
transparent = true
)";

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "/scenes/test.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SceneFile, ReadsEverySection) {
  const Scene s = parse_scene(kFull, "/scenes/test.toml");
  EXPECT_EQ(s.output.folder, "/scenes/frames");
  EXPECT_EQ(s.output.pattern, "shot_{:05d}.exr");
  EXPECT_EQ(s.render.width, 320);
  EXPECT_EQ(s.render.height, 180);
  EXPECT_EQ(s.output.fps, 30.0);
  EXPECT_EQ(s.output.first_frame, 2);
  EXPECT_EQ(s.output.last_frame, 9);
  EXPECT_EQ(s.output.aovs, (std::vector<std::string>{"beauty", "Z", "id"}));
  EXPECT_EQ(s.output.compression, "piz");
  EXPECT_NEAR(s.camera.fov_y_degrees, 2.0 * std::atan(12.0 / 85.0) * 180.0 / M_PI, 1e-4);
  EXPECT_TRUE(s.camera_given);
  EXPECT_FALSE(parse_scene("[head]\nrig = \"x\"\n", "/scenes/t.toml").camera_given) << "the renderer frames the head";
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].type, Light::Type::directional);
  EXPECT_TRUE(s.lights[0].shadow);
  EXPECT_EQ(s.lights[1].type, Light::Type::point);
  EXPECT_FLOAT_EQ(s.lights[1].intensity, 90000.0f);
  EXPECT_EQ(s.head.rig, "/scenes/rigs/head.rig");
  ASSERT_EQ(s.head.materials.count("skin"), 1u);
  EXPECT_FLOAT_EQ(s.head.materials.at("skin").roughness, 0.45f);
  EXPECT_TRUE(s.head.materials.at("eyes").eye);
  EXPECT_EQ(s.animation.constant.weights, (std::vector<float>{1.0f, -0.5f}));
  EXPECT_NEAR(s.animation.constant.jaw_radians, 8.0 * M_PI / 180.0, 1e-6);
  EXPECT_EQ(s.render.subdivision_level, 3);
  EXPECT_TRUE(s.render.transparent);
  EXPECT_EQ(s.hash.size(), 16u);
}

TEST(SceneFile, ATypoNamesTheLineColumnAndSuggests) {
  const std::string e = error_of("[head]\nrig = \"x.obj\"\n[render]\nsubdivison = 2\n");
  EXPECT_NE(e.find("/scenes/test.toml:4:1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'subdivison' in [render]"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'subdivision'"), std::string::npos) << e;
}

TEST(SceneFile, AnUnknownSectionIsAnError) {
  const std::string e = error_of("[head]\nrig = \"x.obj\"\n[camra]\nfov = 30\n");
  EXPECT_NE(e.find("unknown key 'camra'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'camera'"), std::string::npos) << e;
}

TEST(SceneFile, WrongTypesAndRangesSayWhatWasExpected) {
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[camera]\nfov = \"wide\"\n").find("test.toml:4:7: [camera] fov: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[render]\nsamples = 3\n").find("expected 1, 4 or 8"), std::string::npos);
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[render]\nsubdivision = 9\n").find("expected an integer in [0, 4]"),
            std::string::npos);
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[[light]]\ntype = \"spot\"\n").find("expected one of directional, point"),
            std::string::npos);
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[output]\naovs = [\"beauty\", \"crytomatte\"]\n").find("did you mean"),
            std::string::npos);
  EXPECT_NE(error_of("[head]\nrig = \"x\"\n[output]\naovs = [\"Z\", \"motion\", \"Z\"]\n")
                .find("test.toml:4:24: [output] aovs: \"Z\" is listed twice"),
            std::string::npos);
}

TEST(SceneFile, NanAndInfinityAreRefusedWithTheKey) {
  // Issue 19: NaN slipped through `v < lo || v > hi` and rendered empty or NaN frames.
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {"[camera]\nfov = nan\n", "[camera] fov: expected a finite number"},
      {"[camera]\nnear = inf\n", "[camera] near: expected a finite number"},
      {"[camera]\nposition = [0, nan, 700]\n", "[camera] position: expected a finite number"},
      {"[[light]]\nintensity = nan\n", "intensity: expected a finite number"},
      {"[[light]]\ndirection = [nan, 1, 1]\n", "direction: expected a finite number"},
      {"[animation]\njaw_degrees = nan\n", "jaw_degrees: expected a finite number"},
      {"[animation]\nweights = [1, nan]\n", "weights: expected a finite number"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(std::string("[head]\nrig = \"x\"\n") + c.text);
    EXPECT_NE(message.find("test.toml:"), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.text << " -> " << message;
  }
}

TEST(SceneFile, BrokenTomlAndMissingHeadAreClear) {
  EXPECT_NE(error_of("[head\nrig = 1").find("test.toml:1:"), std::string::npos);
  EXPECT_NE(error_of("[camera]\nfov = 30\n").find("no [head] table"), std::string::npos);
}

TEST(FrameFileName, FormatsPaddedNumbers) {
  EXPECT_EQ(frame_file_name("frame_{:04d}.exr", 7), "frame_0007.exr");
  EXPECT_EQ(frame_file_name("f{}.exr", 123), "f123.exr");
  EXPECT_EQ(frame_file_name("f{:02d}.exr", 123), "f123.exr");
  EXPECT_THROW(frame_file_name("frame.exr", 1), Error);
  EXPECT_THROW(frame_file_name("frame_{:x}.exr", 1), Error);
}

TEST(SceneFile, BrowsAreSwitchableAndOnlyForAudioDrivenScenes) {
  const std::string audio = "[head]\nrig = \"x\"\n[animation]\naudio = \"a.wav\"\nmodel = \"m\"\n";
  EXPECT_TRUE(parse_scene(audio, "/scenes/x.toml").animation.brows) << "on by default";
  EXPECT_FALSE(parse_scene(audio + "brows = false\n", "/scenes/x.toml").animation.brows);
  const std::string e = error_of("[head]\nrig = \"x\"\n[animation]\nfile = \"a.json\"\nbrows = false\n");
  EXPECT_NE(e.find("brows"), std::string::npos) << e;
  EXPECT_NE(e.find("audio-driven"), std::string::npos) << e;
  EXPECT_TRUE(parse_scene(audio + "text = \"Map the mouth.\"\ntrust_script = true\n", "/scenes/x.toml").animation.trust_script);
  const std::string lone = error_of(audio + "trust_script = true\n");
  EXPECT_NE(lone.find("trust_script is about a script"), std::string::npos) << lone;
}

TEST(SceneFile, PosteriorScaleIsForRecognitionWithoutAScript) {
  const std::string audio = "[head]\nrig = \"x\"\n[animation]\naudio = \"a.wav\"\nmodel = \"m\"\n";
  EXPECT_FALSE(parse_scene(audio, "/scenes/x.toml").animation.posterior_scale) << "unset: the default";
  EXPECT_EQ(parse_scene(audio + "posterior_scale = 0\n", "/scenes/x.toml").animation.posterior_scale, 0.0);
  const std::string scripted = error_of(audio + "text = \"Map the mouth.\"\nposterior_scale = 0.5\n");
  EXPECT_NE(scripted.find("posterior_scale is about recognition without a script"), std::string::npos) << scripted;
  const std::string negative = error_of(audio + "posterior_scale = -1\n");
  EXPECT_NE(negative.find("posterior_scale"), std::string::npos) << negative;
  const std::string file = error_of("[head]\nrig = \"x\"\n[animation]\nfile = \"a.json\"\nposterior_scale = 0.2\n");
  EXPECT_NE(file.find("posterior_scale needs audio"), std::string::npos) << file;
}

// Issue 35: what a hostile or mistaken scene file did before it was contained. Each case
// is an error that names the file, the line and the key.
TEST(SceneFile, HostileValuesAreRefusedWithTheFileLineAndKey) {
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      // Writes outside the output folder, formats chosen by extension.
      {"[output]\npattern = \"../x_{}.exr\"\n", "test.toml:4:11: [output] pattern: output pattern \"../x_{}.exr\" must be a file name"},
      {"[output]\npattern = \"/tmp/x_{}.exr\"\n", "[output] pattern: output pattern \"/tmp/x_{}.exr\" must be a file name"},
      {"[output]\npattern = \"/dev/null{}\"\n", "[output] pattern"},
      {"[output]\npattern = \"frame_{}.png\"\n", "the name must end in .exr"},
      {"[output]\npreview = \"/dev/null\"\n", "[output] preview: expected a file name ending in .mp4"},
      {"[output]\npreview = \"movie.gif\"\n", "[output] preview: expected a file name ending in .mp4, got \"movie.gif\""},
      {"[output]\npreview = \"frame_0000.exr\"\n", "[output] preview: expected a file name ending in .mp4"},
      {"[output]\ncontact_sheet = \"sheet.jpg\"\n", "[output] contact_sheet: expected a file name ending in .png"},
      // A newline in a name would end a line of a farm script.
      {"[output]\nfolder = \"out\\n#SBATCH --wrap=touch /tmp/pwned\"\n", "[output] folder: a file name may not hold control characters"},
      {"[animation]\nfile = \"a\\u001b.json\"\n", "[animation] file: a file name may not hold control characters"},
      // Bounded work.
      {"[output]\ncontact_sheet_tile_width = 4096\ncontact_sheet_columns = 100\n", "make a sheet wider than 16384"},
      {"[output]\nwidth = 16384\nheight = 16384\n", "16384x16384 is more than the 33177600 pixels"},
      {"[output]\nlast_frame = 2147483647\n", "[output] last_frame: expected an integer in [0, 10000000]"},
      // Degenerate cameras.
      {"[camera]\nposition = [0, 0, 600]\nup = [0, 0, 1]\n", "[camera] up: must not be zero or along the view direction"},
      {"[camera]\nup = [0, 0, 0]\n", "[camera] up: must not be zero"},
      {"[camera]\nnear = 10\nfar = 10\n", "[camera] far: must be greater than near"},
      // Numbers that overflow the shading or half-float output.
      {"[[light]]\ndirection = [1e30, 1, 1]\nshadow = true\n", "[[light]] direction: expected numbers in [-1e+06, 1e+06]"},
      {"[[light]]\nintensity = 1e12\n", "[[light]] intensity: expected a value in [0, 10000]"},
      // Two lights may cast (a map each); a third would be silently unshadowed.
      {"[[light]]\nshadow = true\n[[light]]\nshadow = true\n[[light]]\nshadow = true\n",
       "test.toml:8:10: [[light]] shadow: at most 2 lights cast shadows"},
      {"[[light]]\ncolour = [1e30, 1, 1]\n", "[[light]] colour: expected numbers in [0, 100]"},
      {"[render]\nbackground = [1e5, 0, 0]\n", "[render] background: expected numbers in [0, 10000]"},
      {"[environment]\nintensity = 1e6\n", "[environment] intensity: expected a value in [0, 1000]"},
      {"[head.materials.skin]\nbase_colour = [1e30, 0, 0]\n", "[head.materials.skin] base_colour: expected numbers in [0, 1]"},
      {"[animation]\nweights = [1e20, 0]\n", "[animation] weights: expected numbers in [-10000, 10000]"},
      // An empty script is not "no script".
      {"[animation]\naudio = \"a.wav\"\nmodel = \"m\"\ntext = \"\"\n", "[animation] text: the script is empty"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string("[head]\nrig = \"x\"\n") + c.text;
    const std::string message = error_of(text);
    EXPECT_NE(message.find("test.toml:"), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.text << " -> " << message;
  }
  // The limits themselves are valid: the largest frame, a bright point light.
  EXPECT_EQ(error_of("[head]\nrig = \"x\"\n[output]\nwidth = 7680\nheight = 4320\n[[light]]\ntype = \"point\"\n"
                     "intensity = 1e9\n"),
            "");
}

TEST(FrameRange, OneGrammarBoundedAndWhole) {
  EXPECT_EQ(parse_frame_range("7"), (FrameRange{7, 7}));
  EXPECT_EQ(parse_frame_range("0-10"), (FrameRange{0, 10}));
  EXPECT_EQ(parse_frame_range("10000000"), (FrameRange{kMaxFrame, kMaxFrame}));
  for (const char* bad : {"2147483647", "0-99999999", "0-2147483647", "-3", "5-3", "1.5", "", "0x10", "1-", "-", "3 ",
                          "1-2-3", "+4"}) {
    const std::string message = testing::error_message([&] { parse_frame_range(bad); });
    EXPECT_NE(message.find("--frames"), std::string::npos) << bad << " -> " << message;
  }
  EXPECT_NE(testing::error_message([] { parse_frame_range("2147483647"); }).find("out of range (at most 10000000)"),
            std::string::npos);
  EXPECT_NE(testing::error_message([] { parse_frame_range("0-x", "farm status --frames"); }).find("farm status --frames"),
            std::string::npos);
}

TEST(LastFrame, AnAnimationTooLongForTheFrameCounterIsAnError) {
  OutputSettings o;
  o.fps = 1000;
  EXPECT_EQ(last_frame(o, 2.0), 1999);
  EXPECT_NE(testing::error_message([&] { last_frame(o, 1.8e16); }).find("more than the 10000000 frames"), std::string::npos);
}

}  // namespace speechface::scene

namespace speechface::scene {
TEST(SceneFile, TheRecognizerIsWordsOrPhonesAndWordsAreEnglish) {
  const std::string head = "[head]\nrig = \"x\"\n[animation]\naudio = \"a.wav\"\nmodel = \"m\"\n";
  EXPECT_EQ(parse_scene(head + "recognizer = \"phones\"\n", "/scenes/test.toml").animation.recognizer, "phones");
  EXPECT_EQ(parse_scene(head, "/scenes/test.toml").animation.recognizer, "");
  EXPECT_NE(error_of(head + "recognizer = \"word\"\n").find("[animation] recognizer"), std::string::npos);
  EXPECT_NE(error_of(head + "language = \"ja\"\nrecognizer = \"words\"\n").find("words are English"), std::string::npos);
}
}  // namespace speechface::scene

namespace speechface::scene {
// A still of a character: its shapes by any spelling, a typo named, a weight past 1 refused.
TEST(SceneFile, AStillOfACharacterGivesItsShapesByName) {
  const Scene s = parse_scene("[head]\nrig = \"c.fbx\"\narkit_head = \"../assets/head\"\n[animation]\n"
                              "shapes = { jawOpen = 0.5, eyeBlink_L = 1 }\n",
                              "/scenes/test.toml");
  EXPECT_EQ(s.head.arkit_head, "/scenes/../assets/head");
  EXPECT_FLOAT_EQ(shape_share(s.animation.constant, "jawOpen"), 0.5f);
  EXPECT_FLOAT_EQ(shape_share(s.animation.constant, "eyeBlinkLeft"), 1.0f);
  std::string e = error_of("[head]\nrig = \"c.fbx\"\n[animation]\nshapes = { jawOpn = 0.5 }\n");
  EXPECT_NE(e.find("test.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'jawOpen'"), std::string::npos) << e;
  e = error_of("[head]\nrig = \"c.fbx\"\n[animation]\nshapes = { jawOpen = 2 }\n");
  EXPECT_NE(e.find("expected a weight in [0, 1]"), std::string::npos) << e;
}
}  // namespace speechface::scene
