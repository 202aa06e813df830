#include "render/frame_writer.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include <fstream>

#include "testing.h"

namespace speechface::render {
namespace fs = std::filesystem;

static Image tiny(float value) {
  Image img{4, 3, {"R", "G", "B", "A", "Z", "id"}, {}};
  img.pixels.assign(4 * 3 * 6, value);
  return img;
}

TEST(FrameWriter, WritesEveryQueuedFrame) {
  testing::TempDir dir;
  FrameWriter writer(2, 2);
  for (int f = 0; f < 12; ++f)
    writer.submit(dir.path() / ("f" + std::to_string(f) + ".exr"), tiny(static_cast<float>(f)), {});
  writer.finish();
  EXPECT_EQ(writer.written(), 12u);
  for (int f = 0; f < 12; ++f) {
    const Image back = read_image(dir.path() / ("f" + std::to_string(f) + ".exr"));
    EXPECT_EQ(back.pixels[0], static_cast<float>(f));
  }
}

TEST(FrameWriter, ReportsAWorkersErrorToTheCaller) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "file") << "x";
  FrameWriter writer(1, 1);
  writer.submit(dir.path() / "file" / "f.exr", tiny(1.0f), {});  // parent is a file
  EXPECT_THROW(writer.finish(), Error);
}

}  // namespace speechface::render
