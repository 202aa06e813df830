#include "arkit/arkit_track.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/file.h"
#include "core/shape_names.h"
#include "head/rig_file.h"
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

const std::filesystem::path kHead = std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "assets/head";

// `arkit ANIM --out` and `animate --format arkit-*`: the format by name or extension, checked
// before the solve; the rig must have the animation's components.
TEST(ArkitTrack, ASolvedTrackIsWrittenInTheFormatAskedAndFitsTheMethodsFace) {
  testing::TempDir dir;
  const int components = head::read_rig(kHead / "rig/rig.json").components;
  const scene::Animation rest = scene::rest_animation(0.2, 25.0, components);
  const ArkitTrack csv = write_solved_track(dir.path() / "sub" / "t.csv", "", rest, kHead);
  EXPECT_EQ(csv.frames.size(), rest.frames.size());
  EXPECT_EQ(read_file(dir.path() / "sub" / "t.csv", "the track").rfind("Timecode,BlendShapeCount,", 0), 0u);
  const ArkitTrack json = write_solved_track(dir.path() / "t.data", "arkit-json", rest, kHead);
  EXPECT_EQ(read_arkit_json(dir.path() / "t.data").frames.size(), rest.frames.size());
  const TrackFit fit = track_fit(json);
  EXPECT_LT(fit.marker_mean_mm, 0.5) << "rest is rest";
  EXPECT_GE(fit.marker_worst_mm, fit.marker_mean_mm);

  EXPECT_NE(testing::error_message([&] { write_solved_track(dir.path() / "t.csv", "fbx", rest, "/no/such/head"); })
                .find("unknown ARKit format 'fbx'"),
            std::string::npos)
      << "the format is checked before the head is read";
  const std::string message = testing::error_message(
      [&] { write_solved_track(dir.path() / "u.csv", "", scene::rest_animation(0.2, 25.0, components + 1), kHead); });
  EXPECT_NE(message.find("face components but"), std::string::npos) << message;
  EXPECT_NE(message.find("rig build"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "u.csv"));
}

// `retarget --anim`: a track `speechface arkit` wrote is read as it is, an animation solved.
TEST(ArkitTrack, ReadOrSolveTakesATrackAsItIsAndSolvesAnAnimation) {
  testing::TempDir dir;
  ArkitTrack track;
  track.fps = 30.0;
  track.frames.resize(2);
  track.frames[1].arkit[17] = 0.75f;
  write_arkit_json(dir.path() / "track.json", track);
  const ArkitTrack read = read_or_solve_track(dir.path() / "track.json", "/no/such/head");
  ASSERT_EQ(read.frames.size(), 2u);
  EXPECT_EQ(read.frames[1].arkit[17], 0.75f);
  EXPECT_EQ(read.fps, 30.0);
  const int components = head::read_rig(kHead / "rig/rig.json").components;
  scene::write_animation_json(dir.path() / "anim.json", scene::rest_animation(0.2, 25.0, components));
  EXPECT_EQ(read_or_solve_track(dir.path() / "anim.json", kHead).frames.size(), 5u);
}

// Live Link Face's CSV in (`retarget --anim X.csv`): ours reads back; a recorded one, whose
// columns are found by name (any order, Live Link's or Face Cap's spelling, a BOM and CRLF
// lines) reads too; what it lacks or holds wrong is an error naming the file and the line.
TEST(ArkitTrack, LiveLinkCsvReadsBackByColumnName) {
  testing::TempDir dir;
  ArkitTrack track;
  track.fps = 25.0;
  track.frames.resize(30);  // 1.2 s: the timecodes reach into a second second
  for (size_t t = 0; t < track.frames.size(); ++t) {
    track.frames[t].arkit[17] = static_cast<float>(t) / 29.0f;  // jawOpen
    track.frames[t].left_eye_yaw = 0.125f;
  }
  write_live_link_csv(dir.path() / "ours.csv", track);
  const ArkitTrack back = read_live_link_csv(dir.path() / "ours.csv");
  EXPECT_EQ(back.fps, 25.0);
  ASSERT_EQ(back.frames.size(), 30u);
  for (size_t t = 0; t < back.frames.size(); ++t) EXPECT_NEAR(back.frames[t].arkit[17], track.frames[t].arkit[17], 1e-6f);
  EXPECT_EQ(back.frames[3].left_eye_yaw, 0.125f);
  const ArkitTrack via = read_or_solve_track(dir.path() / "ours.csv", "/no/such/head");  // read, not solved
  EXPECT_EQ(via.frames.size(), 30u);

  // A recording's layout: columns reversed, Face Cap's "_L" spelling, a BOM, CRLF, 60 fps.
  const auto& names = arkit_shape_names();
  std::string header = "\xEF\xBB\xBFTimecode,BlendShapeCount";
  for (size_t i = names.size(); i-- > 0;) {
    std::string n = names[i];
    if (n.size() > 4 && n.compare(n.size() - 4, 4, "Left") == 0) n = n.substr(0, n.size() - 4) + "_L";
    header += "," + n;
  }
  std::string csv = header + "\r\n";
  for (int f = 0; f < 70; ++f) {
    csv += "00:00:" + std::string(f < 60 ? "00" : "01") + ":" + std::to_string(f % 60) + ".000,52";
    for (size_t i = names.size(); i-- > 0;) csv += names[i] == "jawOpen" ? ",0.5" : ",0";
    csv += "\r\n";
  }
  std::ofstream(dir.path() / "phone.csv", std::ios::binary) << csv;
  const ArkitTrack phone = read_live_link_csv(dir.path() / "phone.csv");
  EXPECT_EQ(phone.fps, 60.0);
  ASSERT_EQ(phone.frames.size(), 70u);
  EXPECT_EQ(phone.frames[65].arkit[17], 0.5f);
  EXPECT_EQ(phone.frames[65].arkit[0], 0.0f);

  auto error_of = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.path() / name, std::ios::binary) << text;
    return testing::error_message([&] { read_live_link_csv(dir.path() / name); });
  };
  std::string no_jaw = csv;
  no_jaw.replace(no_jaw.find(",jawOpen"), 8, ",jawOpem");
  const std::string missing = error_of("missing.csv", no_jaw);
  EXPECT_NE(missing.find("missing.csv"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing JawOpen"), std::string::npos) << missing;
  std::string big = csv;
  big.replace(big.find(",0.5"), 4, ",1.5");
  const std::string outside = error_of("big.csv", big);
  EXPECT_NE(outside.find("line 2"), std::string::npos) << outside;
  EXPECT_NE(outside.find("jawOpen"), std::string::npos) << outside;
  std::string spaced = big;  // a blank line after the header: the error names the file's own line
  spaced.insert(spaced.find("\r\n") + 2, "\r\n");
  const std::string blank = error_of("spaced.csv", spaced);
  EXPECT_NE(blank.find("line 3"), std::string::npos) << blank;
  std::string absurd = csv;  // a frame number past any rate: refused, not taken as the fps
  absurd.replace(absurd.find("00:00:00:3."), 11, "00:00:00:99999999999.");
  const std::string timecode = error_of("absurd.csv", absurd);
  EXPECT_NE(timecode.find("line 5"), std::string::npos) << timecode;
  EXPECT_NE(timecode.find("HH:MM:SS:FF"), std::string::npos) << timecode;
  const std::string short_one = error_of("short.csv", csv.substr(0, csv.find("00:00:00:20")));
  EXPECT_NE(short_one.find("less than a second"), std::string::npos) << short_one;
}

TEST(ArkitTrack, TheFitIsTheMeanAndWorstOverFrames) {
  ArkitTrack track;
  EXPECT_EQ(track_fit(track).marker_mean_mm, 0.0);
  track.frames.resize(2);
  track.frames[0].marker_residual_mm = 1.0f, track.frames[0].lip_residual_mm = 2.0f;
  track.frames[1].marker_residual_mm = 3.0f, track.frames[1].lip_residual_mm = 4.0f;
  const TrackFit fit = track_fit(track);
  EXPECT_DOUBLE_EQ(fit.marker_mean_mm, 2.0);
  EXPECT_DOUBLE_EQ(fit.marker_worst_mm, 3.0);
  EXPECT_DOUBLE_EQ(fit.lip_mean_mm, 3.0);
}

}  // namespace
}  // namespace speechface::arkit
