#include "render/exr.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "testing.h"

namespace speechface::render {
namespace fs = std::filesystem;

static Image gradient(int w, int h) {
  Image img{w, h, {"R", "G", "B", "A", "Z"}, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.pixels.push_back(static_cast<float>(x) / static_cast<float>(w));
      img.pixels.push_back(static_cast<float>(y) / static_cast<float>(h));
      img.pixels.push_back(0.5f);
      img.pixels.push_back(1.0f);
      img.pixels.push_back(1000.0f + static_cast<float>(x) * 0.001f);  // needs float precision
    }
  return img;
}

TEST(Exr, RoundTripsHalfColourAndFloatDepth) {
  testing::TempDir dir;
  const Image img = gradient(37, 21);
  const fs::path path = dir.path() / "frame.exr";
  write_exr(path, img, {.compression = "zip", .metadata = {{"speechface:frame", "7"}}});

  const Image back = read_image(path);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 21);
  ASSERT_EQ(back.channels, img.channels);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const bool depth = i % 5 == 4;
    // half has 11 significant bits; Z is stored as 32-bit float and comes back exactly.
    const float tolerance = depth ? 0.0f : std::abs(img.pixels[i]) * 1e-3f + 1e-4f;
    ASSERT_NEAR(back.pixels[i], img.pixels[i], tolerance) << "value " << i;
  }
}

TEST(Exr, WritingTwiceGivesTheSameBytes) {
  testing::TempDir dir;
  const Image img = gradient(16, 16);
  write_exr(dir.path() / "a.exr", img);
  // Across a second boundary: a wall-clock time stamp in the header would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_exr(dir.path() / "b.exr", img);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  EXPECT_EQ(bytes(dir.path() / "a.exr"), bytes(dir.path() / "b.exr"));
}

// Half floats end at 65504: a brighter half value is clamped to it (not stored as infinity),
// and a float channel keeps what it holds.
TEST(Exr, HalfChannelsClampAt65504AndFloatChannelsKeepTheirValues) {
  testing::TempDir dir;
  Image img = gradient(8, 4);
  img.pixels[0] = 1e6f;        // pixel 0's R
  img.pixels[1] = -70000.0f;   // its G
  img.pixels[4] = 1e6f;        // its Z
  img.pixels[5 + 2] = 65504.0f;  // pixel 1's B, at the limit
  const fs::path path = dir.path() / "bright.exr";
  write_exr(path, img);
  const Image back = read_image(path);
  EXPECT_EQ(back.pixels[0], 65504.0f);
  EXPECT_EQ(back.pixels[1], -65504.0f);
  EXPECT_EQ(back.pixels[4], 1e6f);
  EXPECT_EQ(back.pixels[5 + 2], 65504.0f);
  EXPECT_NEAR(back.pixels[5], img.pixels[5], 1e-3f);  // the rest as they were
}

// A non-finite value in a half channel means the scene's numbers overflowed: refused, naming
// the channel and the pixel, and nothing is written, in a later part of a multi-part file too.
TEST(Exr, ANonFiniteHalfValueIsRefusedAndNothingIsWritten) {
  testing::TempDir dir;
  Image img = gradient(8, 4);
  img.pixels[5 * 5 + 3] = std::numeric_limits<float>::infinity();  // pixel 5's A
  const fs::path path = dir.path() / "overflow.exr";
  try {
    write_exr(path, img);
    FAIL() << "an infinite alpha was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("channel A"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pixel 5"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));

  Image late = gradient(8, 4);
  late.pixels[3 * 5 + 4] = std::nanf("");  // pixel 3's Z, stored as half here, in the second part
  ExrOptions parts;
  parts.float_channels = {};
  parts.parts = {{"beauty", {"R", "G", "B", "A"}}, {"depth", {"Z"}}};
  const fs::path multipart = dir.path() / "parts.exr";
  EXPECT_THROW(write_exr(multipart, late, parts), Error);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a part or a temporary file was left";
}

TEST(Exr, AnUncreatableFolderIsAnError) {
  testing::TempDir dir;
  const Image img = gradient(4, 4);
  // A path whose parent is a regular file cannot be created.
  std::ofstream(dir.path() / "blocker") << "x";
  EXPECT_THROW(write_exr(dir.path() / "blocker" / "f.exr", img), Error);
}

TEST(Exr, ReadingANonImageNamesTheFile) {
  testing::TempDir dir;
  const fs::path bogus = dir.path() / "bogus.exr";
  std::ofstream(bogus) << "not an image";
  try {
    read_image(bogus);
    FAIL() << "read a text file as an image";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bogus.exr"), std::string::npos) << e.what();
  }
}

}  // namespace speechface::render
