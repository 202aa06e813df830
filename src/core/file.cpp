#include "core/file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace speechface {
namespace fs = std::filesystem;

std::string read_file(const fs::path& path, std::string_view what, std::uintmax_t max_bytes) {
  const std::string prefix = "cannot open " + std::string(what) + ": ";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail_in_file(path, prefix + "no such file");
  if (fs::is_directory(status)) fail_in_file(path, prefix + "it is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_in_file(path, prefix + std::strerror(errno));
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes)
      fail_in_file(path, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                             " this reader accepts");
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) fail_in_file(path, "read error: " + std::string(std::strerror(errno)));
  return bytes.str();
}

}  // namespace speechface
