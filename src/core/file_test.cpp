#include "core/file.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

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

// A device or a FIFO is refused before it is opened: /dev/zero would feed a reader without
// end and a FIFO would block it for ever (issue 35).
TEST(ReadFile, DevicesAndFifosAreRefusedByName) {
  const std::string zero = testing::error_message([] { read_file("/dev/zero", "the scene file"); });
  EXPECT_NE(zero.find("/dev/zero: cannot open the scene file: it is a character device, expected a regular file"),
            std::string::npos)
      << zero;
  testing::TempDir dir;
  const std::filesystem::path fifo = dir.path() / "scene.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string pipe = testing::error_message([&] { read_file(fifo, "the scene file"); });
  EXPECT_NE(pipe.find("it is a FIFO (named pipe), expected a regular file"), std::string::npos) << pipe;
  EXPECT_NE(testing::error_message([&] { require_regular_file(fifo, "the recording"); }).find("FIFO"),
            std::string::npos);
}

TEST(ReadFile, RequireRegularFileGivesTheSizeAndHoldsTheBound) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "a.wav", std::ios::binary) << std::string(300, 'x');
  EXPECT_EQ(require_regular_file(dir.path() / "a.wav", "the recording"), 300u);
  EXPECT_NE(testing::error_message([&] { require_regular_file(dir.path() / "a.wav", "the recording", 299); })
                .find("more than the 299 bytes the recording may hold"),
            std::string::npos);
}

}  // namespace
}  // namespace speechface
