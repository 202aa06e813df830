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

TEST(SelectAovs, PicksChannelGroupsInOrder) {
  Image full{1, 1, {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "id"},
             {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}};
  const Image s = select_aovs(full, {"id", "beauty"});
  EXPECT_EQ(s.channels, (std::vector<std::string>{"id", "R", "G", "B", "A"}));
  EXPECT_EQ(s.pixels, (std::vector<float>{12, 1, 2, 3, 4}));
  EXPECT_THROW(select_aovs(full, {"specular"}), Error);
}

}  // namespace speechface::render
