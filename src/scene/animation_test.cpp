#include "scene/animation.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/shape_names.h"
#include "testing.h"

namespace speechface::scene {

static Animation sample() {
  Animation a;
  a.fps = 25.0;
  a.components = 2;
  const float weights[3][2] = {{0.0f, 1.0f}, {2.0f, -1.0f}, {4.0f, 0.5f}};
  for (int n = 0; n < 3; ++n) {
    FaceState s;
    s.weights.assign(weights[n], weights[n] + 2);
    s.jaw_radians = 0.1f * static_cast<float>(n);
    a.frames.push_back(s);
  }
  return a;
}

TEST(Animation, JsonAndCsvRoundTrip) {
  testing::TempDir dir;
  for (const char* name : {"a.json", "a.csv"}) {
    const auto path = dir.path() / name;
    std::string(name).ends_with(".json") ? write_animation_json(path, sample()) : write_animation_csv(path, sample());
    const Animation b = read_animation(path);
    EXPECT_NEAR(b.fps, 25.0, 1e-6) << name;
    ASSERT_EQ(b.frames.size(), 3u) << name;
    EXPECT_FLOAT_EQ(b.frames[1].weights[0], 2.0f) << name;
    EXPECT_FLOAT_EQ(b.frames[1].weights[1], -1.0f) << name;
    EXPECT_NEAR(b.frames[2].jaw_radians, 0.2f, 1e-6f) << name;
  }
}

TEST(Animation, AtTimeInterpolatesAndHolds) {
  const Animation a = sample();
  EXPECT_FLOAT_EQ(a.at_time(0.02).weights[0], 1.0f);  // half-way between frames 0 and 1
  EXPECT_FLOAT_EQ(a.at_time(10.0).weights[0], 4.0f);  // held after the end
  EXPECT_FLOAT_EQ(a.at_time(-1.0).weights[1], 1.0f);
}

TEST(Animation, BadFilesNameTheLine) {
  testing::TempDir dir;
  const auto path = dir.path() / "bad.csv";
  std::ofstream(path) << "frame,time,w1,jaw_degrees\n0,0,1,0\n1,0.04,oops,0\n";
  try {
    read_animation(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3:"), std::string::npos) << e.what();
  }
  const auto json = dir.path() / "bad.json";
  std::ofstream(json) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 2, "frames": [{"weights": [1]}]})";
  EXPECT_THROW(read_animation(json), Error);

  // jaw_degrees and channels: every frame or none (a missing one would read as 0).
  const auto mixed = dir.path() / "mixed.json";
  for (const char* frames : {R"([{"weights": [1], "jaw_degrees": 3}, {"weights": [1]}])",
                             R"([{"weights": [1]}, {"weights": [1], "channels": {"blink_left": 1}}])"}) {
    std::ofstream(mixed) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 1, "frames": )"
                         << frames << "}";
    try {
      read_animation(mixed);
      ADD_FAILURE() << frames;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("frame 1: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("all frames or none"), std::string::npos) << e.what();
    }
  }
}

}  // namespace speechface::scene

namespace speechface::scene {
TEST(Animation, AFileWithoutJawSaysSo) {
  testing::TempDir dir;
  Animation a = sample();
  a.has_jaw = false;
  for (const char* name : {"n.json", "n.csv"}) {
    const auto path = dir.path() / name;
    std::string(name).ends_with(".json") ? write_animation_json(path, a) : write_animation_csv(path, a);
    const Animation b = read_animation(path);
    EXPECT_FALSE(b.has_jaw) << name;
    EXPECT_EQ(b.components, 2) << name;
    EXPECT_FLOAT_EQ(b.frames[2].weights[1], 0.5f) << name;
  }
}
}  // namespace speechface::scene

namespace speechface::scene {
// A character's ARKit / Oculus shapes survive JSON and CSV, drive a rig's shape in any of
// its spellings, interpolate, and a name no set knows, or a weight past 1, is refused.
TEST(Animation, CharacterShapesRoundTripAndAreChecked) {
  testing::TempDir dir;
  Animation a = sample();
  a.has_shapes = true;
  for (FaceState& f : a.frames) f.shapes.assign(named_shape_names().size(), 0.0f);
  const int jaw = named_shape_index("jawOpen"), blink = named_shape_index("eyeBlinkLeft"), aa = named_shape_index("viseme_aa");
  ASSERT_GE(jaw, 0);
  a.frames[1].shapes[static_cast<size_t>(jaw)] = 0.8f;
  a.frames[2].shapes[static_cast<size_t>(blink)] = 1.0f;
  a.frames[2].shapes[static_cast<size_t>(aa)] = 0.25f;
  for (const char* name : {"s.json", "s.csv"}) {
    const auto path = dir.path() / name;
    std::string(name).ends_with(".json") ? write_animation_json(path, a) : write_animation_csv(path, a);
    const Animation b = read_animation(path);
    EXPECT_TRUE(b.has_shapes) << name;
    EXPECT_FLOAT_EQ(shape_share(b.frames[1], "jawOpen"), 0.8f) << name;
    EXPECT_FLOAT_EQ(shape_share(b.frames[2], "eyeBlink_L"), 1.0f) << name << ": Face Cap's spelling";
    EXPECT_FLOAT_EQ(shape_share(b.frames[2], "Face|EyeBlinkLeft"), 1.0f) << name << ": an exporter's prefix";
    EXPECT_FLOAT_EQ(shape_share(b.frames[2], "viseme_aa"), 0.25f) << name;
    EXPECT_EQ(shape_share(b.frames[2], "eyeBlinkRight"), 0.0f) << name;
  }
  EXPECT_FLOAT_EQ(shape_share(a.at_time(0.02), "jawOpen"), 0.4f);  // half-way between frames 0 and 1
  EXPECT_EQ(shape_share(sample().frames[0], "jawOpen"), 0.0f) << "no shapes: nothing moves";

  const auto csv = dir.path() / "typo.csv";
  std::ofstream(csv) << "frame,time,w1,jawOpn\n0,0,1,0\n";
  std::string e = testing::error_message([&] { read_animation(csv); });
  EXPECT_NE(e.find("did you mean 'jawOpen'"), std::string::npos) << e;
  const auto json = dir.path() / "past.json";
  std::ofstream(json) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 1,
      "frames": [{"weights": [0], "shapes": {"jawOpen": 1.5}}]})";
  e = testing::error_message([&] { read_animation(json); });
  EXPECT_NE(e.find("frame 0: shape jawOpen"), std::string::npos) << e;
  const auto uneven = dir.path() / "uneven.json";
  std::ofstream(uneven) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 1,
      "frames": [{"weights": [0], "shapes": {"jawOpen": 0.5}}, {"weights": [0]}]})";
  e = testing::error_message([&] { read_animation(uneven); });
  EXPECT_NE(e.find("frame 1: has no \"shapes\""), std::string::npos) << e;
}

// The eye channels (blinks, gaze) survive JSON and CSV, interpolate like the weights, and a
// channel the format does not know, or a lid past shut, is refused naming it.
TEST(Animation, EyeChannelsRoundTripAndAreChecked) {
  testing::TempDir dir;
  Animation a = sample();
  a.has_eyes = true;
  a.frames[1].eyes.blink_left = 1.0f;
  a.frames[1].eyes.blink_right = 0.5f;
  a.frames[1].eyes.gaze_yaw_radians = 0.05f;
  a.frames[2].eyes.gaze_pitch_radians = -0.03f;
  a.frames[2].eyes.brow_raise_left = 0.4f;
  a.frames[2].eyes.brow_raise_right = 0.3f;
  for (const char* name : {"e.json", "e.csv"}) {
    const auto path = dir.path() / name;
    std::string(name).ends_with(".json") ? write_animation_json(path, a) : write_animation_csv(path, a);
    const Animation b = read_animation(path);
    EXPECT_TRUE(b.has_eyes) << name;
    EXPECT_TRUE(b.has_jaw) << name;
    EXPECT_FLOAT_EQ(b.frames[1].eyes.blink_left, 1.0f) << name;
    EXPECT_FLOAT_EQ(b.frames[1].eyes.blink_right, 0.5f) << name;
    EXPECT_NEAR(b.frames[1].eyes.gaze_yaw_radians, 0.05f, 1e-6f) << name;
    EXPECT_NEAR(b.frames[2].eyes.gaze_pitch_radians, -0.03f, 1e-6f) << name;
    EXPECT_FLOAT_EQ(b.frames[2].eyes.brow_raise_left, 0.4f) << name;
    EXPECT_FLOAT_EQ(b.frames[2].eyes.brow_raise_right, 0.3f) << name;
    EXPECT_FLOAT_EQ(shape_share(b.frames[2], "brow_raise_left"), 0.4f) << name;
    EXPECT_NEAR(b.frames[2].jaw_radians, 0.2f, 1e-6f) << name;
    EXPECT_FLOAT_EQ(shape_share(b.frames[1], "blink_right"), 0.5f) << name;
    EXPECT_EQ(shape_share(b.frames[1], "gaze_yaw_degrees"), 0.0f) << "an angle drives no shape";
    EXPECT_EQ(shape_share(b.frames[1], "smile"), 0.0f) << "no channel of that name";
  }
  EXPECT_FLOAT_EQ(a.at_time(0.02).eyes.blink_left, 0.5f);  // half-way between frames 0 and 1
  EXPECT_FLOAT_EQ(sample().at_time(0.02).eyes.blink_left, 0.0f);

  const auto csv = dir.path() / "typo.csv";
  std::ofstream(csv) << "frame,time,w1,jaw_degrees,blink_lft\n0,0,1,0,0\n";
  std::string e = testing::error_message([&] { read_animation(csv); });
  EXPECT_NE(e.find("typo.csv:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'blink_left'"), std::string::npos) << e;
  const auto json = dir.path() / "shut.json";
  std::ofstream(json) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 1,
      "frames": [{"weights": [0], "channels": {"blink_left": 1.5}}]})";
  e = testing::error_message([&] { read_animation(json); });
  EXPECT_NE(e.find("frame 0: channel blink_left"), std::string::npos) << e;
  // A file from before the brows: its eye channels read as they were, the brows at rest.
  const auto older = dir.path() / "older.json";
  std::ofstream(older) << R"({"format": "speechface-anim", "version": 1, "fps": 25, "components": 1,
      "frames": [{"weights": [0], "channels": {"blink_left": 0.5, "blink_right": 0.5,
                  "gaze_yaw_degrees": 0, "gaze_pitch_degrees": 0}}]})";
  const Animation old = read_animation(older);
  EXPECT_FLOAT_EQ(old.frames[0].eyes.blink_left, 0.5f);
  EXPECT_EQ(old.frames[0].eyes.brow_raise_left, 0.0f);
}
}  // namespace speechface::scene

namespace speechface::scene {
namespace {
std::string read_error(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return testing::error_message([&] { read_animation(path); });
}
constexpr const char* kHead = R"({"format": "speechface-anim", "version": 1, )";
}  // namespace

// Issue 35: animation files come from other people. A rate no render reaches, weights that
// overflow the morph and numbers that are not numbers are refused by file, line and key.
TEST(Animation, HostileJsonIsRefusedNamingTheKey) {
  testing::TempDir dir;
  const auto json = dir.path() / "a.json";
  struct Case {
    std::string body;
    const char* says;
  } cases[] = {
      {R"("fps": 1e-300, "components": 0, "frames": [{"weights": []}]})", "\"fps\": a frame rate of"},
      {R"("fps": 25, "components": 1, "frames": [{"weights": [1e20]}]})", "frame 0: weight 1 = "},
      {R"("fps": 25, "components": 1, "frames": [{"weights": [1], "jaw_degrees": 1e30}]})", "frame 0: jaw_degrees = "},
      {R"("fps": 25, "components": 1, "frames": [{"weights": ["1"]}]})", "frame 0: weights: expected numbers, got \"1\""},
      {R"("fps": "fast", "components": 1, "frames": []})", "\"fps\": expected a number"},
      {R"("fps": 25, "components": 2.5, "frames": []})", "\"components\": expected a whole number"},
      {R"("fps": 25, "components": 1, "frames": [{"weights": [1], "jaw_degrees": "open"}]})", "jaw_degrees: expected a number"},
      {R"("fps": 25, "components": 1, "frames": [{"weights": [1], "channels": [1]}]})", "\"channels\" must be an object"},
  };
  for (const Case& c : cases) {
    const std::string message = read_error(json, kHead + c.body);
    EXPECT_NE(message.find(json.string() + ": "), std::string::npos) << c.body << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.body << " -> " << message;
    EXPECT_EQ(message.find("internal"), std::string::npos) << message;
  }
  EXPECT_NE(read_error(json, "[1, 2]").find("expected a JSON object"), std::string::npos);
  // A type nlohmann would throw for deep inside is still named as the file's.
  const std::string deep = read_error(json, std::string(kHead) + R"("fps": 25, "components": 1, "frames": [{"weights": [1],
    "channels": {"blink_left": 0.5}}], "version": "one"})");
  EXPECT_NE(deep.find(json.string()), std::string::npos) << deep;
}

TEST(Animation, HostileCsvIsRefusedNamingTheLineAndColumn) {
  testing::TempDir dir;
  const auto csv = dir.path() / "a.csv";
  struct Case {
    const char* rows;
    const char* says;
  } cases[] = {
      {"0,0,nan\n1,0.04,1\n", "a.csv:2:3: expected a finite decimal number for a weight, got \"nan\""},
      {"0,0,inf\n", "a.csv:2:3: expected a finite decimal number"},
      {"0,0,0x1p127\n", "a.csv:2:3: expected a finite decimal number for a weight, got \"0x1p127\""},
      {"0,0,1.5x\n", "got \"1.5x\""},
      {"0,0,1e20\n", "a.csv:2:1: weight 1 = "},
      {"0,0,1\n1,1e8,1\n", "a frame rate of"},
      {"0,0,1\n1,0.000001,1\n2,0.000002,1\n", "a frame rate of"},
      {"0,0,1\n1,0.04,1\n2,0.08,1\n3,0.5,1\n", "a.csv:5:1: time 0.5 after 0.08: the rows must be evenly spaced"},
      {"0,0,1\n1,0,1\n", "a.csv:3:1: time 0 after 0"},
  };
  for (const Case& c : cases) {
    const std::string message = read_error(csv, std::string("frame,time,w1\n") + c.rows);
    EXPECT_NE(message.find(c.says), std::string::npos) << c.rows << " -> " << message;
  }
  // The rate comes from every row, not the first two: 30 fps rounded to milliseconds.
  std::ofstream(csv, std::ios::binary) << "frame,time,w1\n0,0,0\n1,0.033,0\n2,0.067,0\n3,0.100,0\n";
  EXPECT_NEAR(read_animation(csv).fps, 30.0, 1e-9);
}

TEST(Animation, DevicesAndFifosAreNotRead) {
  EXPECT_NE(testing::error_message([] { read_animation("/dev/zero"); }).find("it is a character device"), std::string::npos);
}

}  // namespace speechface::scene
