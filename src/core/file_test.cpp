#include "core/file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "testing.h"

namespace speechface {
namespace {

TEST(ReadFile, ReadsAFileWhole) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "a.txt", std::ios::binary) << std::string(100000, 'x') << "end";
  EXPECT_EQ(read_file(dir.path() / "a.txt").size(), 100003u);
}

TEST(ReadFile, MissingFoldersAndOversizedFilesAreClearErrors) {
  testing::TempDir dir;
  EXPECT_NE(testing::error_message([&] { read_file(dir.path() / "no.toml", "the scene file"); })
                .find("no.toml: cannot open the scene file: no such file"),
            std::string::npos);
  EXPECT_NE(testing::error_message([&] { read_file(dir.path()); }).find("it is a folder"), std::string::npos);
  std::ofstream(dir.path() / "big", std::ios::binary) << std::string(5000, 'x');
  EXPECT_NE(testing::error_message([&] { read_file(dir.path() / "big", "x", 1000); }).find("more than the 1000"),
            std::string::npos);
}

// A device or a pipe has no size to check first: the bound holds while reading, so a file
// that names /dev/zero ends in an error, not in memory exhaustion.
TEST(ReadFile, AnEndlessDeviceStopsAtTheBound) {
  EXPECT_NE(testing::error_message([] { read_file("/dev/zero", "x", 1 << 20); }).find("more than the 1048576"),
            std::string::npos);
}

}  // namespace
}  // namespace speechface
