#include "core/subprocess.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "core/error.h"

extern char** environ;

namespace speechface {

namespace {

// Starts argv[0] (looked up in PATH) with `actions` applied in the child; throws Error.
pid_t spawn(const std::vector<std::string>& argv, const posix_spawn_file_actions_t* actions) {
  if (argv.empty()) throw Error("run_program: no program given");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0].c_str(), actions, nullptr, args.data(), environ);
  if (rc != 0) throw Error(argv[0] + ": cannot be started: " + std::strerror(rc));
  return pid;
}

// Its exit status, 128 + signal when killed.
int wait_for(pid_t pid, const std::string& name) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(name + ": waiting for it failed: " + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

// Starts argv[0] with one end of a new pipe as its `child_fd` (stdin or stdout); returns
// its pid and leaves the other end, for this process, in *ours.
pid_t spawn_with_pipe(const std::vector<std::string>& argv, int child_fd, int* ours) {
  if (argv.empty()) throw Error("run_program: no program given");
  int fds[2];
  if (pipe(fds) != 0) throw Error(argv[0] + ": cannot make a pipe: " + std::strerror(errno));
  const int theirs = child_fd == STDIN_FILENO ? fds[0] : fds[1];
  *ours = child_fd == STDIN_FILENO ? fds[1] : fds[0];
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, theirs, child_fd);
  posix_spawn_file_actions_addclose(&actions, *ours);
  pid_t pid = 0;
  try {
    pid = spawn(argv, &actions);
  } catch (...) {
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  posix_spawn_file_actions_destroy(&actions);
  close(theirs);
  return pid;
}

}  // namespace

int run_program(const std::vector<std::string>& argv, const std::filesystem::path& working_dir) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!working_dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, working_dir.c_str());
  pid_t pid = 0;
  try {
    pid = spawn(argv, &actions);
  } catch (...) {
    posix_spawn_file_actions_destroy(&actions);
    throw;
  }
  posix_spawn_file_actions_destroy(&actions);
  return wait_for(pid, argv[0]);
}

int run_program_output(const std::vector<std::string>& argv, std::string* output) {
  int fd = -1;
  const pid_t pid = spawn_with_pipe(argv, STDOUT_FILENO, &fd);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  const int status = wait_for(pid, argv[0]);
  if (output) *output = std::move(text);
  return status;
}

PipeToProgram::PipeToProgram(const std::vector<std::string>& argv) : name_(argv.empty() ? "" : argv[0]) {
  // A reader that dies would otherwise kill this process with SIGPIPE on the next write;
  // ignored, the write fails with EPIPE and becomes an Error naming the program.
  std::signal(SIGPIPE, SIG_IGN);
  pid_ = spawn_with_pipe(argv, STDIN_FILENO, &fd_);
}

PipeToProgram::~PipeToProgram() {
  if (pid_ < 0) return;
  if (fd_ >= 0) close(fd_);
  kill(pid_, SIGTERM);
  try {
    wait_for(pid_, name_);
  } catch (...) {  // nothing more to do for a child that cannot be waited for
  }
}

void PipeToProgram::write(const void* data, size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(name_ + ": cannot write to it (" + std::strerror(errno) + "): it has stopped");
    p += n;
    bytes -= static_cast<size_t>(n);
  }
}

int PipeToProgram::finish() {
  close(fd_);
  fd_ = -1;
  const int status = wait_for(pid_, name_);
  pid_ = -1;
  return status;
}

}  // namespace speechface
