// Running an external program without a shell: the argument vector goes to posix_spawnp as
// it is, so no file name, utterance name or path can ever be read as a command.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace speechface {

// Runs argv[0] (looked up in PATH) with `argv`, in `working_dir` when not empty, and waits.
// Returns its exit status (128 + signal when killed). Throws Error when it cannot start.
int run_program(const std::vector<std::string>& argv, const std::filesystem::path& working_dir = {});

// The same, with the program's standard output returned in *output.
int run_program_output(const std::vector<std::string>& argv, std::string* output);

// A program fed through its standard input (ffmpeg encoding frames as they are made).
// One owner of the child: the destructor of an unfinished one closes the pipe, terminates
// the child and waits, so no process outlives an error.
class PipeToProgram {
 public:
  explicit PipeToProgram(const std::vector<std::string>& argv);  // throws Error
  ~PipeToProgram();
  PipeToProgram(const PipeToProgram&) = delete;
  PipeToProgram& operator=(const PipeToProgram&) = delete;

  // Throws Error naming the program when it has gone (its input closed) or writing fails.
  void write(const void* data, size_t bytes);
  // Closes its input and waits: the exit status, 128 + signal when killed.
  int finish();

 private:
  std::string name_;
  int fd_ = -1;
  int pid_ = -1;
};

}  // namespace speechface
