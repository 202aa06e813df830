#include "arkit/arkit_track.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/shape_names.h"
#include "testing.h"

namespace speechface::arkit {
namespace {

TEST(ArkitTrack, TheCsvHasLiveLinkFacesColumnsInItsOrder) {
  const auto& c = live_link_columns();
  ASSERT_EQ(c.size(), 63u);  // Timecode, BlendShapeCount, 52 shapes, 9 rotations
  EXPECT_EQ(c[0], "Timecode");
  EXPECT_EQ(c[1], "BlendShapeCount");
  EXPECT_EQ(c[2], "EyeBlinkLeft");
  EXPECT_EQ(c[19], "JawOpen");
  EXPECT_EQ(c[53], "TongueOut");
  EXPECT_EQ(c[54], "HeadYaw");
  EXPECT_EQ(c[62], "RightEyeRoll");
}

TEST(ArkitTrack, CsvRowsCarryTimecodeCountAndWeights) {
  ArkitTrack track;
  track.fps = 30.0;
  track.frames.resize(31);
  track.frames[30].arkit[17] = 0.25f;  // jawOpen at 1 s
  const std::string csv = live_link_csv(track);
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  for (int i = 0; i <= 30; ++i) std::getline(in, row);
  EXPECT_EQ(row.substr(0, 16), "00:00:01:00.000,");
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 63u);
  EXPECT_EQ(cells[1], "61");
  EXPECT_EQ(cells[19], "0.25");
}

TEST(ArkitTrack, JsonReadsBackAndRefusesWeightsOutsideTheBox) {
  testing::TempDir dir;
  ArkitTrack track;
  track.fps = 25.0;
  track.frames.resize(3);
  track.frames[1].arkit[20] = 0.5f;
  track.frames[2].visemes[1] = 1.0f;
  write_arkit_json(dir.path() / "t.json", track);
  const ArkitTrack back = read_arkit_json(dir.path() / "t.json");
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_EQ(back.frames[1].arkit[20], 0.5f);
  EXPECT_EQ(back.frames[2].visemes[1], 1.0f);

  std::ifstream in(dir.path() / "t.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("0.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 3, "1.5");
  std::ofstream(dir.path() / "bad.json") << text;
  const std::string e = testing::error_message([&] { read_arkit_json(dir.path() / "bad.json"); });
  EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
  EXPECT_NE(e.find("frame 1"), std::string::npos) << e;
}

}  // namespace
}  // namespace speechface::arkit
