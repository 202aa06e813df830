// What every fuzz target shares: the input as a file (the product's readers take paths, as
// users give them), and the rule that decides what is a finding. A clear speechface::Error
// is the right answer to bad input; anything else escaping a reader (another exception,
// a crash, a sanitizer report, an allocation beyond libFuzzer's -rss_limit_mb) is a bug.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.h"

namespace speechface::fuzz {

// A folder of this process's own under the temporary folder, made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("speechface-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path path = scratch() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                               static_cast<std::streamsize>(size));
  return path;
}

// Runs `read`; a speechface::Error is the expected answer, any other exception aborts (the
// fuzzer records the input). Returns 0 as libFuzzer wants.
template <typename Read>
int expect_clear_errors(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: %s escaped the reader instead of a speechface::Error\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace speechface::fuzz
