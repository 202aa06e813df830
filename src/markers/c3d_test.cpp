#include "markers/c3d.h"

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
  data.rate = 120;
  data.first_frame = 33;
  data.resize(frames);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-900.0, 900.0);
  for (auto& p : data.positions) p = {coord(rng), coord(rng), coord(rng)};
  for (int g = 0; g < frames; g += 7) data.at(g, g % markers) = gap_position();
  return data;
}

TEST(Vax, DecodesKnownBitPatterns) {
  // VAX F 1.0 is the word 0x4080 (exponent 129, fraction .1 binary): bytes 80 40 00 00.
  const unsigned char one[4] = {0x80, 0x40, 0x00, 0x00};
  const unsigned char minus_two[4] = {0x00, 0xC1, 0x00, 0x00};
  const unsigned char zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(vax_to_float(one), 1.0f);
  EXPECT_EQ(vax_to_float(minus_two), -2.0f);
  EXPECT_EQ(vax_to_float(zero), 0.0f);
}

TEST(Vax, EncodesWhatItDecodes) {
  for (float v : {1.0f, -2.0f, 3.14159265f, -1234.5f, 1e-30f, 1e30f, 0.076232255f}) {
    unsigned char bytes[4];
    float_to_vax(v, bytes);
    EXPECT_EQ(vax_to_float(bytes), v) << v;
  }
}

TEST(C3d, OptotrakHeaderFacts) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data_dir);
  const auto file = data_dir / "c3d" / "Optotrak.c3d";
  const C3dInfo info = read_c3d_info(file);
  EXPECT_EQ(info.processor, C3dProcessor::intel);
  EXPECT_EQ(info.points, 54);
  EXPECT_EQ(info.rate, 30);
  EXPECT_EQ(info.declared_frames, 1149);
  EXPECT_EQ(info.first_frame, 1);  // ezc3d's frame 0
  EXPECT_TRUE(info.float_storage);
  EXPECT_EQ(info.analog_values_per_frame, 0);
  EXPECT_EQ(info.units, "mm");
  ASSERT_EQ(info.labels.size(), 54u);
  EXPECT_EQ(info.labels[0], "Marker_1");
  EXPECT_EQ(info.labels[53], "Marker_54");
  // This copy holds 28,640 bytes: 29 whole frames of 864 bytes after the data start.
  EXPECT_EQ(info.frame_bytes, 54 * 16);
  EXPECT_EQ(info.complete_frames_in_file, 29);
}

TEST(C3d, OptotrakTruncationIsAnErrorUnlessAsked) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data_dir);
  const auto file = data_dir / "c3d" / "Optotrak.c3d";
  const std::string error = testing::error_message([&] { read_markers(file); });
  EXPECT_NE(error.find("Optotrak.c3d: byte 28640: truncated: expected 1149 frames of 864 bytes from byte 3584"),
            std::string::npos)
      << error;
  const MarkerData data = read_c3d(file, {.keep_complete_frames = true});
  EXPECT_EQ(data.frames, 29);
  EXPECT_EQ(data.marker_count(), 54);
  EXPECT_EQ(data.first_frame, 1);
  EXPECT_NEAR(data.at(0, 0).x(), 326.3137512, 1e-6);
  EXPECT_NEAR(data.at(0, 0).z(), -366.1706238, 1e-6);
}

TEST(C3d, QualisysHeaderFactsAndAnalogSkipped) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data_dir);
  const auto file = data_dir / "c3d" / "Qualisys.c3d";
  const C3dInfo info = read_c3d_info(file);
  EXPECT_EQ(info.points, 55);
  EXPECT_EQ(info.rate, 200);
  EXPECT_EQ(info.first_frame, 705);  // ezc3d's 704, counted from 0
  EXPECT_EQ(info.declared_frames, 340);
  EXPECT_FLOAT_EQ(static_cast<float>(info.scale), -0.076232255f);
  EXPECT_EQ(info.analog_values_per_frame, 690);  // 69 channels x 10 samples, skipped
  EXPECT_EQ(info.complete_frames_in_file, 340);

  const MarkerData data = read_markers(file);
  EXPECT_EQ(data.frames, 340);
  EXPECT_EQ(data.labels[0], "L_IAS");
  // Had the analog block been mis-sized, frames would shear into garbage: a valid
  // marker never jumps more than a few millimetres between two 5 ms frames.
  int valid = 0;
  double largest_step = 0;
  for (int m = 0; m < data.marker_count(); ++m)
    for (int f = 1; f < data.frames; ++f)
      if (data.valid(f, m) && data.valid(f - 1, m)) {
        ++valid;
        largest_step = std::max(largest_step, (data.at(f, m) - data.at(f - 1, m)).norm());
      }
  EXPECT_GT(valid, 55 * 339 / 2);
  EXPECT_LT(largest_step, 50.0);
}

void patch_byte(const std::filesystem::path& file, long offset, char value) {
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekp(offset);
  io.put(value);
}

TEST(C3d, AcceptsTheQualisysReservedBytes) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data_dir);
  // Qualisys writes 0, 0 where other writers repeat the header's 1 and 0x50.
  std::ifstream qualisys(data_dir / "c3d" / "Qualisys.c3d", std::ios::binary);
  char section[2];
  qualisys.seekg(512);
  qualisys.read(section, 2);
  EXPECT_EQ(section[0], 0);
  EXPECT_EQ(section[1], 0);

  testing::TempDir dir;
  const MarkerData data = random_markers(5, 3, 6);
  write_c3d(dir.path() / "q.c3d", data);
  patch_byte(dir.path() / "q.c3d", 512, 0);
  patch_byte(dir.path() / "q.c3d", 513, 0);
  EXPECT_EQ(read_markers(dir.path() / "q.c3d").frames, 5);
}

TEST(C3d, RealRecordingSurvivesTrcAndC3dRoundTrips) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data_dir);
  const MarkerData original = read_markers(data_dir / "c3d" / "Qualisys.c3d");
  testing::TempDir dir;
  write_trc(dir.path() / "q.trc", original);
  write_c3d(dir.path() / "q.c3d", original);  // float storage: the recording's floats stay exact
  for (const char* name : {"q.trc", "q.c3d"}) {
    const MarkerData back = read_markers(dir.path() / name);
    EXPECT_EQ(back.labels, original.labels) << name;
    EXPECT_EQ(back.first_frame, original.first_frame) << name;
    EXPECT_EQ(back.rate, original.rate) << name;
    ASSERT_EQ(back.positions.size(), original.positions.size()) << name;
    size_t differing = 0;
    for (size_t i = 0; i < original.positions.size(); ++i)
      differing += original.positions[i].hasNaN() ? !back.positions[i].hasNaN() : back.positions[i] != original.positions[i];
    EXPECT_EQ(differing, 0u) << name;
  }
}

TEST(C3d, SaturatedHeaderFallsBackToPointFrames) {
  testing::TempDir dir;
  const auto file = dir.path() / "long.c3d";
  MarkerData data = random_markers(10, 2, 7);
  data.first_frame = 1;
  write_c3d(file, data);
  patch_byte(file, 8, '\xff');  // last frame 65535: what a writer puts for longer takes
  patch_byte(file, 9, '\xff');
  const C3dInfo info = read_c3d_info(file);
  EXPECT_EQ(info.declared_frames, 10);  // POINT:FRAMES
  EXPECT_EQ(read_markers(file).frames, 10);
}

struct Variant {
  C3dProcessor processor;
  bool float_storage;
};

void PrintTo(const Variant& v, std::ostream* out) {
  *out << c3d_processor_name(v.processor) << (v.float_storage ? " float" : " integer");
}

class C3dRoundTrip : public ::testing::TestWithParam<Variant> {};

TEST_P(C3dRoundTrip, WrittenFileReadsBackEqual) {
  testing::TempDir dir;
  const MarkerData data = random_markers(40, 300, 3);  // 300 labels: LABELS and LABELS2
  const C3dWriteOptions options{.processor = GetParam().processor, .float_storage = GetParam().float_storage};
  write_c3d(dir.path() / "take.c3d", data, options);
  const C3dInfo info = read_c3d_info(dir.path() / "take.c3d");
  EXPECT_EQ(info.processor, GetParam().processor);
  EXPECT_EQ(info.float_storage, GetParam().float_storage);
  const MarkerData back = read_markers(dir.path() / "take.c3d");
  EXPECT_EQ(back.labels, data.labels);
  EXPECT_EQ(back.rate, data.rate);
  EXPECT_EQ(back.first_frame, data.first_frame);
  ASSERT_EQ(back.frames, data.frames);
  const double tolerance = GetParam().float_storage ? 0.0 : std::abs(info.scale) / 2 + 1e-9;
  for (int f = 0; f < data.frames; ++f)
    for (int m = 0; m < data.marker_count(); ++m) {
      ASSERT_EQ(back.valid(f, m), data.valid(f, m)) << f << " " << m;
      if (!data.valid(f, m)) continue;
      for (int axis = 0; axis < 3; ++axis) {
        const double written = data.at(f, m)[axis];
        // A float file holds each coordinate rounded to float.
        const double expected = GetParam().float_storage ? static_cast<float>(written) : written;
        EXPECT_LE(std::abs(back.at(f, m)[axis] - expected), tolerance) << "frame " << f << " marker " << m;
      }
    }
}

INSTANTIATE_TEST_SUITE_P(AllProcessorsAndStorage, C3dRoundTrip,
                         ::testing::Values(Variant{C3dProcessor::intel, true}, Variant{C3dProcessor::intel, false},
                                           Variant{C3dProcessor::dec, true}, Variant{C3dProcessor::dec, false},
                                           Variant{C3dProcessor::mips, true}, Variant{C3dProcessor::mips, false}),
                         [](const auto& variant) {
                           return std::string(c3d_processor_name(variant.param.processor)) +
                                  (variant.param.float_storage ? "Float" : "Integer");
                         });

// Inputs the fuzzer found (tests/fuzz/regressions/c3d/, docs/reliability.md), each now a
// clear error instead of undefined behaviour.
TEST(C3d, FuzzFindingsAreClearErrors) {
  const std::filesystem::path dir = std::filesystem::path(SPEECHFACE_SOURCE_DIR) / "tests/fuzz/regressions/c3d";
  // 255 dimensions of up to 255 each overflowed the parameter's element count (UBSan).
  const std::string m = testing::error_message([&] { read_c3d(dir / "parameter_dimensions_overflow.c3d"); });
  EXPECT_NE(m.find("expected at most 7 dimensions"), std::string::npos) << m;
}

TEST(C3d, ConvertsUnitsToMillimetres) {
  testing::TempDir dir;
  MarkerData data = random_markers(3, 2, 4);
  for (auto& p : data.positions) p /= 1000.0;
  data.units = "m";
  write_c3d(dir.path() / "m.c3d", data);
  const MarkerData back = read_markers(dir.path() / "m.c3d");
  EXPECT_EQ(back.units, "mm");
  EXPECT_NEAR(back.at(1, 1).x(), data.at(1, 1).x() * 1000.0, 1e-3);
}

TEST(C3d, ErrorsNameTheByteAndWhatWasExpected) {
  testing::TempDir dir;
  const auto file = dir.path() / "cut.c3d";
  write_c3d(file, random_markers(10, 4, 5));
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, 1024 + 100);
  std::string error = testing::error_message([&] { read_markers(file); });
  EXPECT_NE(error.find("cut.c3d: byte 1124: truncated: expected 10 frames of 64 bytes"), std::string::npos) << error;
  std::filesystem::resize_file(file, 700);
  error = testing::error_message([&] { read_markers(file); });
  EXPECT_NE(error.find("cut.c3d: byte "), std::string::npos) << error;
  EXPECT_NE(error.find("the file ends at byte 700, expected the parameter section's blocks"), std::string::npos)
      << error;
  EXPECT_GT(size, 1124u);

  std::ofstream(dir.path() / "not.c3d", std::ios::binary) << std::string(600, 'x');
  error = testing::error_message([&] { read_markers(dir.path() / "not.c3d"); });
  EXPECT_NE(error.find("not.c3d: byte 1: expected the C3D key 0x50 (80), found 120"), std::string::npos) << error;
}

}  // namespace
}  // namespace speechface::markers
