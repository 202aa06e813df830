#include "markers/marker_file.h"

#include <gtest/gtest.h>

#include <cmath>

#include "markers/c3d.h"
#include "markers/markers.h"
#include "testing.h"

namespace speechface::markers {
namespace {
namespace fs = std::filesystem;

// Two markers over 10 frames at 100 Hz; the second has a 2-frame gap at frames 4-5.
MarkerData two_markers() {
  MarkerData data;
  data.labels = {"nose", "chin"};
  data.rate = 100;
  data.resize(10);
  for (int f = 0; f < 10; ++f) {
    data.at(f, 0) = {1.0 * f, 2.0, 3.0};
    data.at(f, 1) = {0.0, -1.0 * f, 5.0};
  }
  data.at(4, 1) = data.at(5, 1) = gap_position();
  return data;
}

TEST(MarkerFile, InfoCountsTheGapsAndKeepsTheDocumentedOrder) {
  testing::TempDir dir;
  write_trc(dir.path() / "a.trc", two_markers());
  const MarkerFileInfo m = describe_marker_file(dir.path() / "a.trc");
  std::vector<std::string> keys;
  for (const auto& [key, value] : m.info.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"markers", "rate", "frames", "first_frame", "units", "duration", "gaps", "labels"}));
  EXPECT_EQ(m.info["markers"], 2);
  EXPECT_EQ(m.info["frames"], 10);
  EXPECT_EQ(m.info["gaps"], 2);
  EXPECT_DOUBLE_EQ(m.info["duration"].get<double>(), 0.1);
  EXPECT_EQ(m.labels, (std::vector<std::string>{"nose", "chin"}));
  EXPECT_FALSE(m.truncated());
  EXPECT_EQ(m.to_text(), "markers: 2\nrate: 100.0\nframes: 10\nfirst_frame: 1\nunits: mm\nduration: 0.1\ngaps: 2\n"
                         "labels: nose chin\n");
  EXPECT_EQ(m.to_json_text().rfind("{\n  \"markers\": 2,\n  \"rate\": 100.0,", 0), 0u) << m.to_json_text();
}

// Another vendor's label bytes (Latin-1 here) are kept in the text and replaced in the JSON.
TEST(MarkerFile, LabelsThatAreNotUtf8StillPrint) {
  MarkerFileInfo m;
  m.labels = {"\xe9_IAS", "nose"};
  m.info["units"] = "\xe9";
  m.info["labels"] = m.labels;
  EXPECT_EQ(m.to_text(), "units: \xe9\nlabels: \xe9_IAS nose\n");
  EXPECT_NE(m.to_json_text().find("\"\xef\xbf\xbd_IAS\""), std::string::npos) << m.to_json_text();
}

// A truncated C3D is described (what it declares and holds), not refused.
TEST(MarkerFile, ATruncatedC3dIsDescribedWithWhatItHolds) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const MarkerFileInfo m = describe_marker_file(data / "c3d" / "Optotrak.c3d");
  EXPECT_TRUE(m.truncated());
  EXPECT_EQ(m.held_frames, 29);
  EXPECT_EQ(m.declared_frames, 1149);
  EXPECT_EQ(m.info["frames"], 29);
  EXPECT_EQ(m.info["declared_frames"], 1149);
  EXPECT_EQ(m.info["processor"], "Intel");
  EXPECT_EQ(m.info["storage"], "float");
}

TEST(MarkerFile, ConvertFillsGapsAndWritesTheFormatOfTheExtension) {
  testing::TempDir dir;
  write_trc(dir.path() / "a.trc", two_markers());
  EXPECT_FALSE(convert_marker_file(dir.path() / "a.trc", dir.path() / "same.c3d")) << "no filling asked";
  EXPECT_EQ(describe_marker_file(dir.path() / "same.c3d").info["gaps"], 2);
  const auto report = convert_marker_file(dir.path() / "a.trc", dir.path() / "b.C3D", {.fill_gaps_seconds = 0.02});
  ASSERT_TRUE(report);
  EXPECT_EQ(report->filled_gaps, 1);
  EXPECT_EQ(report->filled_frames, 2);
  const MarkerData back = read_c3d(dir.path() / "b.C3D");
  EXPECT_EQ(back.frames, 10);
  EXPECT_NEAR(back.at(4, 1).y(), -4.0, 1e-3) << "interpolated";
  EXPECT_EQ(convert_marker_file(dir.path() / "a.trc", dir.path() / "short.trc", {.fill_gaps_seconds = 0.01})->unfilled.size(),
            1u);
  const std::string message = testing::error_message([&] { convert_marker_file(dir.path() / "a.trc", dir.path() / "c.csv"); });
  EXPECT_NE(message.find("expected an output name ending in .trc or .c3d"), std::string::npos) << message;
}

}  // namespace
}  // namespace speechface::markers
