// Faults a render farm and a user's machine see, against the real binary (issue 19):
// SIGKILL mid-render then --resume gives the bytes of an uninterrupted render; a stale
// partial file a killed writer left is cleared by --resume; two renders into one folder at
// once both finish and leave the same frames (atomic renames of identical bytes: no lock,
// so farm chunks may share a folder); an unwritable folder is refused before rendering; a
// full disk (a 256 kB tmpfs) is a clear error that leaves only complete frames.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "testing.h"

extern char** environ;

namespace speechface {
namespace {
namespace fs = std::filesystem;

// Starts the binary; with `log`, its stderr goes there.
pid_t start(const std::vector<std::string>& args, const fs::path& log = {}) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log.empty()) posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// A small tmpfs at `at` (root only; false where the machine does not allow it), unmounted
// when the returned guard goes.
struct TmpfsMount {
  fs::path at;
  bool mounted = false;
  TmpfsMount(fs::path where, const char* options, unsigned long flags = 0) : at(std::move(where)) {
    fs::create_directories(at);
    mounted = geteuid() == 0 && mount("tmpfs", at.c_str(), "tmpfs", flags, options) == 0;
  }
  ~TmpfsMount() {
    if (mounted) umount2(at.c_str(), MNT_DETACH);
  }
};

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The built-in analytic scene needs no assets: 24 small frames.
std::vector<std::string> render(const fs::path& out, bool resume = false) {
  std::vector<std::string> a{SPEECHFACE_EXE, "render", "--test-scene", "--out", out.string(), "--width", "96",
                             "--height", "64", "--test-frames", "24"};
  if (resume) a.emplace_back("--resume");
  return a;
}

std::vector<fs::path> frames(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".exr") out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    reference_ = dir_.path() / "reference";
    ASSERT_EQ(wait_for(start(render(reference_))), 0);
    ASSERT_EQ(frames(reference_).size(), 24u);
  }
  void expect_same_frames(const fs::path& dir) {
    ASSERT_EQ(frames(dir), frames(reference_));
    for (const fs::path& f : frames(reference_)) EXPECT_EQ(bytes(dir / f), bytes(reference_ / f)) << f;
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_FALSE(is_partial_output(e.path())) << e.path();
  }
  testing::TempDir dir_;
  fs::path reference_;
};

TEST_F(Faults, SigkillMidRenderThenResumeGivesTheSameBytes) {
  const fs::path out = dir_.path() / "killed";
  const pid_t pid = start(render(out));
  // Kill as soon as a few frames exist (or when it has finished, on a very fast machine).
  for (int i = 0; i < 2000 && (!fs::exists(out) || frames(out).size() < 3); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  wait_for(pid);
  for (const fs::path& f : frames(out)) EXPECT_EQ(bytes(out / f), bytes(reference_ / f)) << "complete or absent: " << f;
  ASSERT_EQ(wait_for(start(render(out, true))), 0);
  expect_same_frames(out);
}

TEST_F(Faults, ResumeClearsAPartialFileAKilledWriterLeft) {
  const fs::path out = dir_.path() / "stale";
  fs::create_directories(out);
  const fs::path stale = out / ".frame_0003.exr.partial-999999999-0";  // no such pid
  std::ofstream(stale) << "";
  fs::last_write_time(stale, fs::file_time_type::clock::now() - std::chrono::hours(1));
  ASSERT_EQ(wait_for(start(render(out, true))), 0);
  EXPECT_FALSE(fs::exists(stale));
  expect_same_frames(out);
}

TEST_F(Faults, TwoRendersIntoOneFolderBothFinishWithTheSameFrames) {
  const fs::path out = dir_.path() / "shared";
  const pid_t a = start(render(out)), b = start(render(out));
  EXPECT_EQ(wait_for(a), 0);
  EXPECT_EQ(wait_for(b), 0);
  expect_same_frames(out);
}

TEST_F(Faults, AnUnwritableFolderIsRefusedBeforeRendering) {
  // A read-only file system refuses root too; as another user, folder permissions do.
  const TmpfsMount readonly(dir_.path() / "readonly", "size=1m", MS_RDONLY);
  const fs::path out = readonly.at / "frames";
  if (!readonly.mounted) {
    if (geteuid() == 0) GTEST_SKIP() << "cannot mount a read-only tmpfs here";
    fs::permissions(readonly.at, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const fs::path log = dir_.path() / "readonly.log";
  EXPECT_NE(wait_for(start(render(out), log)), 0);
  EXPECT_FALSE(fs::exists(out) && !frames(out).empty());
  EXPECT_NE(bytes(log).find(out.string()), std::string::npos) << bytes(log);
  if (!readonly.mounted) fs::permissions(readonly.at, fs::perms::owner_all);
}

// A full disk mid-render: a clear error naming the frame it could not write, a non-zero
// exit, every frame under a final name complete (the reference's bytes), no partial file.
TEST_F(Faults, AFullDiskIsAClearErrorAndLeavesOnlyCompleteFrames) {
  const TmpfsMount small(dir_.path() / "full", "size=256k");
  if (!small.mounted) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const fs::path out = small.at / "frames", log = dir_.path() / "full.log";
  EXPECT_NE(wait_for(start(render(out), log)), 0);
  const std::string message = bytes(log);
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  EXPECT_NE(message.find(out.string() + "/frame_"), std::string::npos) << message;
  EXPECT_LT(frames(out).size(), 24u) << "256 kB should not hold every frame";
  for (const fs::path& f : frames(out)) EXPECT_EQ(bytes(out / f), bytes(reference_ / f)) << "complete or absent: " << f;
  for (const auto& e : fs::directory_iterator(out)) EXPECT_FALSE(is_partial_output(e.path())) << e.path();
}

}  // namespace
}  // namespace speechface
