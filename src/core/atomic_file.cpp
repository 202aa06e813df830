#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

#include <atomic>
#include <cctype>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace speechface {

namespace {
constexpr std::string_view kPartialMarker = ".partial-";

// This machine's name as it goes into partial names (letters, digits, '.', '_' only).
const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return std::string("host");
    std::string t;
    for (const char* c = name; *c; ++c)
      t += std::isalnum(static_cast<unsigned char>(*c)) || *c == '.' || *c == '_' ? *c : '_';
    return t.empty() ? std::string("host") : t;
  }();
  return tag;
}

std::filesystem::path make_temp_name(const std::filesystem::path& final_path) {
  // host + pid + a per-process counter: writer threads and concurrent farm jobs on any node
  // never collide, and a later run can tell whether the writer is still alive.
  static std::atomic<unsigned> counter{0};
  std::string name = "." + final_path.filename().string() + std::string(kPartialMarker) + host_tag() + "-" +
                     std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return final_path.parent_path() / name;
}
}  // namespace

void require_replaceable(const std::filesystem::path& final_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // Followed through links: a link to /dev/null must not make the rename look harmless.
  const fs::file_status status = fs::status(final_path, ec);
  if (!fs::exists(status) || fs::is_regular_file(status)) return;
  const char* kind = fs::is_directory(status) ? "a folder"
                     : fs::is_fifo(status)    ? "a FIFO"
                     : fs::is_character_file(status) || fs::is_block_file(status) ? "a device node"
                                                                                  : "not a regular file";
  fail_in_file(final_path, std::string("will not write an output here: it is ") + kind +
                               ", and only a regular file (or a new name) may be replaced");
}

AtomicFile::AtomicFile(std::filesystem::path final_path)
    : final_(std::move(final_path)), temp_(make_temp_name(final_)) {
  require_replaceable(final_);
  if (!final_.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(final_.parent_path(), ec);
    if (ec) fail_in_file(final_.parent_path(), "cannot create output folder: " + ec.message());
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  require_replaceable(final_);  // again: the name may have changed while the file was made
  std::filesystem::rename(temp_, final_, ec);
  if (ec) fail_in_file(final_, "cannot move the finished file into place: " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile file(path);
  // POSIX calls rather than a stream: every short write and the final fsync report errno
  // (a full disk says so), and the bytes are on the disk before the rename publishes them.
  const int fd = ::open(file.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_in_file(path, std::string("cannot write: ") + std::strerror(errno));
  const auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    fail_in_file(path, std::string(what) + std::strerror(error));
  };
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot write: ");
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot write (fsync): ");
  if (::close(fd) != 0) fail_in_file(path, std::string("cannot write (close): ") + std::strerror(errno));
  file.commit();
}

bool is_partial_output(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  return !name.empty() && name.front() == '.' && name.find(kPartialMarker) != std::string::npos;
}

int remove_stale_partials(const std::filesystem::path& folder, double min_age_s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return 0;
  int removed = 0;
  const auto now = fs::file_time_type::clock::now();
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    if (!is_partial_output(e.path())) continue;
    // NAME.partial-HOST-PID-N: a writer on this machine is checked by its pid; one on another
    // machine (or an old name without a host) only by the file's age.
    const std::string name = e.path().filename().string();
    const std::string tail = name.substr(name.find(kPartialMarker) + kPartialMarker.size());
    const std::size_t counter_dash = tail.rfind('-');
    const std::size_t pid_dash = counter_dash == std::string::npos || counter_dash == 0 ? std::string::npos
                                                                                          : tail.rfind('-', counter_dash - 1);
    const std::string host = pid_dash == std::string::npos ? "" : tail.substr(0, pid_dash);
    const long pid = pid_dash == std::string::npos ? 0 : std::strtol(tail.c_str() + pid_dash + 1, nullptr, 10);
    const bool here = !host.empty() && host == host_tag();
    if (here && pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;  // still writing
    if (!here) {
      const auto written = fs::last_write_time(e.path(), ec);
      if (ec || std::chrono::duration<double>(now - written).count() < min_age_s) continue;
    }
    if (fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace speechface
