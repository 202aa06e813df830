#include "core/file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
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
  // Read in pieces and stop at the bound, so a pipe or a device (a rig naming /dev/zero)
  // ends in an error too, not in memory exhaustion.
  std::string bytes;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) {
    bytes.append(piece, static_cast<size_t>(in.gcount()));
    if (bytes.size() > max_bytes)
      fail_in_file(path, "holds more than the " + std::to_string(max_bytes) + " bytes this reader accepts");
  }
  if (in.bad()) fail_in_file(path, "read error: " + std::string(std::strerror(errno)));
  return bytes;
}

}  // namespace speechface
