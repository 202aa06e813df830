#include "core/file.h"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {
const char* kind_of(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}
}  // namespace

std::uintmax_t require_regular_file(const fs::path& path, std::string_view what, std::uintmax_t max_bytes) {
  const std::string prefix = "cannot open " + std::string(what) + ": ";
  std::error_code ec;
  // stat, never open: opening a FIFO blocks until a writer comes.
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail_in_file(path, prefix + (ec && ec != std::errc::no_such_file_or_directory ? ec.message() : "no such file"));
  if (!fs::is_regular_file(status)) fail_in_file(path, prefix + "it is " + kind_of(status) + ", expected a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail_in_file(path, prefix + ec.message());
  if (size > max_bytes)
    fail_in_file(path, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) + " bytes " +
                           std::string(what) + " may hold (docs/reliability.md)");
  return size;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string read_file(const fs::path& path, std::string_view what, std::uintmax_t max_bytes) {
  require_regular_file(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_in_file(path, "cannot open " + std::string(what) + ": " + std::strerror(errno));
  // Read in pieces and stop at the bound: a file that grows while it is read still ends.
  std::string bytes;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) {
    bytes.append(piece, static_cast<size_t>(in.gcount()));
    if (bytes.size() > max_bytes)
      fail_in_file(path, "holds more than the " + std::to_string(max_bytes) + " bytes " + std::string(what) + " may hold");
  }
  if (in.bad()) fail_in_file(path, "read error: " + std::string(std::strerror(errno)));
  return bytes;
}

}  // namespace speechface
