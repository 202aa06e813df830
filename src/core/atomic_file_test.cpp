#include "core/atomic_file.h"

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

}  // namespace speechface
