// One error type for the whole product. Errors in a user's file carry the place
// (file:line:column) and say what was expected, the way pbrt's FileLoc does.
#pragma once
#include <filesystem>
#include <stdexcept>
#include <string>

namespace speechface {

struct FileLoc {
  std::string file;
  int line = 0;    // 1-based; 0 when the place is the whole file
  int column = 0;  // 1-based; 0 when unknown
  std::string str() const;  // "file:line:column", parts left out when unknown
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const FileLoc& where, const std::string& message)
      : std::runtime_error(where.str() + ": " + message) {}
};

// Throws Error("path: message"): for errors that concern a whole file.
[[noreturn]] void fail_in_file(const std::filesystem::path& path, const std::string& message);

}  // namespace speechface
