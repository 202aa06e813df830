#include "core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;

static std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, NothingAppearsUntilCommit) {
  testing::TempDir dir;
  const fs::path target = dir.path() / "sub" / "out.txt";
  {
    AtomicFile file(target);
    std::ofstream(file.temp_path()) << "half";
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(is_partial_output(file.temp_path()));
    EXPECT_EQ(file.temp_path().parent_path(), target.parent_path());
  }  // destroyed without commit: an interrupted write
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(target.parent_path())) << "the temporary file was left behind";
}

TEST(AtomicFile, CommitReplacesAnOldFile) {
  testing::TempDir dir;
  const fs::path target = dir.path() / "out.txt";
  write_file_atomic(target, "old");
  write_file_atomic(target, "new contents");
  EXPECT_EQ(read_all(target), "new contents");
  EXPECT_FALSE(is_partial_output(target));
}

// Issue 35: a preview named /dev/null, run as root, replaced the machine's /dev/null with a
// regular file. An output may only replace a regular file; a device, a FIFO or a folder is
// refused by name and left as it was (through a link too).
TEST(AtomicFile, DevicesFifosAndFoldersAreNeverReplaced) {
  testing::TempDir dir;
  const fs::path fifo = dir.path() / "preview.mp4";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path link = dir.path() / "sheet.png";
  fs::create_symlink("/dev/null", link);
  fs::create_directory(dir.path() / "frame_0000.exr");
  for (const fs::path& p : {fifo, link, dir.path() / "frame_0000.exr"}) {
    const std::string message = testing::error_message([&] { write_file_atomic(p, "bytes"); });
    EXPECT_NE(message.find(p.string() + ": will not write an output here"), std::string::npos) << message;
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_directory(dir.path() / "frame_0000.exr"));
  // Only the three planted names: no temporary file left beside them.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 3);
  EXPECT_NE(testing::error_message([&] { AtomicFile f("/dev/null"); }).find("a device node"), std::string::npos);
}

}  // namespace speechface

namespace speechface {
namespace {

TEST(AtomicFile, StalePartialsOfDeadWritersHereAreRemovedOthersKept) {
  testing::TempDir dir;
  AtomicFile live(dir.path() / "frame.exr");  // ours: this host, a live pid
  std::ofstream(live.temp_path()) << "writing";
  const std::string ours = live.temp_path().filename().string();
  const std::string pid = std::to_string(::getpid());
  // The same host with a pid that cannot exist, and another host with the same pid.
  std::string dead = ours, other = ours;
  dead.replace(dead.rfind(pid), pid.size(), "999999999");
  other.replace(other.find(".partial-") + 9, 0, "otherhost_");
  std::ofstream(dir.path() / dead) << "";
  std::ofstream(dir.path() / other) << "";
  EXPECT_EQ(remove_stale_partials(dir.path()), 1);
  EXPECT_TRUE(std::filesystem::exists(live.temp_path()));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / dead));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / other)) << "a fresh partial of another machine may be live";
}

}  // namespace
}  // namespace speechface
