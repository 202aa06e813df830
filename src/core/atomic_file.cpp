#include "core/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>

#include <atomic>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace speechface {

namespace {
constexpr std::string_view kPartialMarker = ".partial-";

std::filesystem::path make_temp_name(const std::filesystem::path& final_path) {
  // pid + a per-process counter: writer threads and concurrent farm jobs never collide.
  static std::atomic<unsigned> counter{0};
  std::string name = "." + final_path.filename().string() + std::string(kPartialMarker) +
                     std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return final_path.parent_path() / name;
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path)
    : final_(std::move(final_path)), temp_(make_temp_name(final_)) {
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
  std::filesystem::rename(temp_, final_, ec);
  if (ec) fail_in_file(final_, "cannot move the finished file into place: " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) fail_in_file(file.temp_path(), "write failed (disk full or no permission?)");
  }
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
    const std::string name = e.path().filename().string();
    const std::size_t at = name.find(kPartialMarker) + kPartialMarker.size();
    const long pid = std::strtol(name.c_str() + at, nullptr, 10);
    if (pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;  // still writing
    const auto written = fs::last_write_time(e.path(), ec);
    if (ec || std::chrono::duration<double>(now - written).count() < min_age_s) continue;
    if (fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace speechface
