#include "markers/markers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "core/error.h"
#include "testing.h"

namespace speechface::markers {
namespace {

MarkerData random_markers(int frames, int markers, unsigned seed) {
  MarkerData data;
  for (int m = 0; m < markers; ++m) data.labels.push_back("marker_" + std::to_string(m));
  data.rate = 100;
  data.first_frame = 7;
  data.resize(frames);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-150.0, 150.0);
  for (auto& p : data.positions) p = {coord(rng), coord(rng), coord(rng)};
  return data;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string error_of(const std::filesystem::path& path) {
  try {
    read_markers(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void expect_same(const MarkerData& a, const MarkerData& b) {
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.rate, b.rate);
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.units, b.units);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    if (a.positions[i].hasNaN()) {
      EXPECT_TRUE(b.positions[i].hasNaN()) << "entry " << i;
    } else {
      EXPECT_EQ(a.positions[i], b.positions[i]) << "entry " << i;
    }
  }
}

TEST(MarkerData, IndexesFrameMajorAndFindsLabels) {
  MarkerData data = random_markers(3, 4, 1);
  EXPECT_EQ(&data.at(2, 1), &data.positions[2 * 4 + 1]);
  EXPECT_EQ(data.marker_index("marker_3"), 3);
  EXPECT_EQ(data.marker_index("nose"), -1);
  EXPECT_DOUBLE_EQ(data.duration(), 0.03);
}

TEST(Trc, WrittenFileReadsBackEqual) {
  testing::TempDir dir;
  MarkerData data = random_markers(50, 5, 2);
  data.at(3, 1) = gap_position();   // a gap inside
  data.at(49, 4) = gap_position();  // a gap in the last field of the last row
  write_trc(dir.path() / "take.trc", data);
  expect_same(data, read_markers(dir.path() / "take.trc"));
}

TEST(Trc, WritesTheOpenSimLayout) {
  testing::TempDir dir;
  MarkerData data;
  data.labels = {"a", "b"};
  data.rate = 100;
  data.resize(2);
  data.at(0, 0) = {1, 2, 3};
  data.at(0, 1) = {4, 5, 6.5};
  data.at(1, 0) = {1.25, 2, 3};
  write_trc(dir.path() / "x.trc", data);
  std::ifstream in(dir.path() / "x.trc");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
            "100\t100\t2\t2\tmm\t100\t1\t2\n"
            "Frame#\tTime\ta\t\t\tb\t\t\n"
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
            "\n"
            "1\t0\t1\t2\t3\t4\t5\t6.5\n"
            "2\t0.01\t1.25\t2\t3\t\t\t\n");
}

TEST(Trc, ConvertsMetresToMillimetresAndAcceptsShortRows) {
  testing::TempDir dir;
  write_text(dir.path() / "m.trc",
             "PathFileType\t4\t(X/Y/Z)\tm.trc\r\n"
             "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n"
             "60\t60\t2\t2\tm\t60\t10\t2\r\n"
             "Frame#\tTime\tnose\t\t\tchin\t\t\t\r\n"
             "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n"
             "10\t0.15\t0.1\t0.2\t0.3\t1\t2\t3\r\n"
             "11\t0.1667\t0.5\t0.25\t-1\r\n");
  const MarkerData data = read_markers(dir.path() / "m.trc");
  EXPECT_EQ(data.units, "mm");
  EXPECT_EQ(data.first_frame, 10);
  EXPECT_EQ(data.rate, 60);
  EXPECT_EQ(data.labels, (std::vector<std::string>{"nose", "chin"}));
  EXPECT_NEAR(data.at(0, 0).y(), 200.0, 1e-9);
  EXPECT_NEAR(data.at(1, 0).z(), -1000.0, 1e-9);
  EXPECT_FALSE(data.valid(1, 1));  // the short row leaves "chin" out: a gap
}

TEST(Trc, ErrorsNameTheLineAndWhatWasExpected) {
  testing::TempDir dir;
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tbad.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100\t100\t2\t1\tmm\t100\t1\t2\n"
      "Frame#\tTime\tnose\t\t\n"
      "\t\tX1\tY1\tZ1\n\n";
  write_text(dir.path() / "bad.trc", head + "1\t0\t1\tx\t3\n2\t0.01\t1\t2\t3\n");
  EXPECT_NE(error_of(dir.path() / "bad.trc").find("bad.trc:7:7: expected a coordinate of marker 'nose'"),
            std::string::npos)
      << error_of(dir.path() / "bad.trc");
  write_text(dir.path() / "bad.trc", head + "1\t0\t1\t2\t3\n");
  EXPECT_NE(error_of(dir.path() / "bad.trc").find("NumFrames is 2 but 1 frame rows follow"), std::string::npos)
      << error_of(dir.path() / "bad.trc");
  write_text(dir.path() / "bad.trc", head + "1\t0\t1\t2\t3\n3\t0.01\t1\t2\t3\n");
  EXPECT_NE(error_of(dir.path() / "bad.trc").find("bad.trc:8:1: expected frame 2"), std::string::npos)
      << error_of(dir.path() / "bad.trc");
  // Fuzzing (2026-12-17) found NumFrames = 6.9e115 cast to size_t for a reserve: undefined
  // behaviour; now the count is refused against the rows that follow.
  std::string huge = head;
  huge.replace(huge.find("100\t100\t2\t"), 10, "100\t100\t6.88889e115\t");
  write_text(dir.path() / "bad.trc", huge + "1\t0\t1\t2\t3\n");
  EXPECT_NE(error_of(dir.path() / "bad.trc").find("NumFrames is"), std::string::npos) << error_of(dir.path() / "bad.trc");
  write_text(dir.path() / "bad.trc", "hello\n");
  EXPECT_NE(error_of(dir.path() / "bad.trc").find("bad.trc:2: truncated TRC header"), std::string::npos)
      << error_of(dir.path() / "bad.trc");
}

TEST(Csv, ReadsNamedColumnsAndTheRateFromTime) {
  testing::TempDir dir;
  write_text(dir.path() / "take.csv",
             "\xEF\xBB\xBFtime,lip_upper_x,lip_upper_y,lip_upper_z,chin_x,chin_y,chin_z\n"
             "0.50,1,2,3,4,5,6\n"
             "0.51,1.5,2,3,,,\n"
             "0.52,2,2,3,NaN,5,6\n");
  const MarkerData data = read_markers(dir.path() / "take.csv");
  EXPECT_EQ(data.labels, (std::vector<std::string>{"lip_upper", "chin"}));
  EXPECT_EQ(data.rate, 100);
  EXPECT_EQ(data.frames, 3);
  EXPECT_EQ(data.first_frame, 51);
  EXPECT_EQ(data.at(1, 0), Eigen::Vector3d(1.5, 2, 3));
  EXPECT_FALSE(data.valid(1, 1));
  EXPECT_FALSE(data.valid(2, 1));
  EXPECT_TRUE(data.valid(0, 1));
}

TEST(Csv, RefusesUnevenTimesAndBadHeaders) {
  testing::TempDir dir;
  write_text(dir.path() / "a.csv", "time,a_x,a_y,a_z\n0,1,2,3\n0.01,1,2,3\n0.05,1,2,3\n");
  EXPECT_NE(error_of(dir.path() / "a.csv").find("a.csv:4:1: expected uniformly spaced times"), std::string::npos)
      << error_of(dir.path() / "a.csv");
  write_text(dir.path() / "b.csv", "time,a_x,a_z,a_y\n0,1,2,3\n0.01,1,2,3\n");
  EXPECT_NE(error_of(dir.path() / "b.csv").find("b.csv:1:10: expected a column named NAME_y"), std::string::npos)
      << error_of(dir.path() / "b.csv");
}

// Issue 19: absurd rates, frame numbers and infinite coordinates are refused, whatever the
// format allowed; NaN stays a gap.
TEST(ReadMarkers, RefusesImplausibleRatesFramesAndInfiniteCoordinates) {
  testing::TempDir dir;
  write_text(dir.path() / "fast.csv", "time,a_x,a_y,a_z\n0,1,2,3\n0.000001,1,2,3\n");
  EXPECT_NE(error_of(dir.path() / "fast.csv").find("a marker rate of 1000000.000000 Hz is not plausible"),
            std::string::npos)
      << error_of(dir.path() / "fast.csv");
  write_text(dir.path() / "late.csv", "time,a_x,a_y,a_z\n1e9,1,2,3\n1000000000.01,1,2,3\n");
  EXPECT_NE(error_of(dir.path() / "late.csv").find("late.csv:2:1: the first time makes frame 100000000001, outside 0..100000000"), std::string::npos)
      << error_of(dir.path() / "late.csv");
  write_text(dir.path() / "inf.csv", "time,a_x,a_y,a_z\n0,1,2,3\n0.01,1,inf,3\n");
  EXPECT_NE(error_of(dir.path() / "inf.csv").find("inf.csv:3:8: infinite coordinate of marker 'a'"), std::string::npos)
      << error_of(dir.path() / "inf.csv");
}

TEST(ReadMarkers, RefusesUnknownExtensions) {
  EXPECT_NE(error_of("take.bvh").find("take.bvh: unknown marker file type '.bvh'"), std::string::npos);
}

}  // namespace
}  // namespace speechface::markers
