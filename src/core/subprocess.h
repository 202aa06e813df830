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

}  // namespace speechface
