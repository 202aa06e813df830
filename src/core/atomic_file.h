// Outputs appear complete or not at all: write to a hidden temporary name in the
// destination folder, then rename over the final name (atomic on POSIX filesystems).
#pragma once
#include <filesystem>
#include <string_view>

namespace speechface {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write: same folder as the final file, so the rename cannot cross devices.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();  // renames temp -> final; throws Error on failure

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Throws Error unless `final_path` is absent or a regular file: an output never replaces a
// folder, a FIFO or a device node (a preview named /dev/null, run as root, would otherwise
// rename a regular file over the machine's /dev/null). AtomicFile checks it on creation and
// again before the rename.
void require_replaceable(const std::filesystem::path& final_path);

// Writes `bytes` to `path` through an AtomicFile, creating parent folders.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// True when `path` is a temporary file an interrupted AtomicFile left behind.
bool is_partial_output(const std::filesystem::path& path);

// Removes the partial outputs in `folder` that a killed process left. The temporary name
// carries the writer's host and pid: one written on this machine goes when that pid is not
// alive; one from another machine of a farm when it is older than `min_age_s` (a live writer
// finishes a frame in far less). Returns how many were removed.
int remove_stale_partials(const std::filesystem::path& folder, double min_age_s = 60.0);

}  // namespace speechface
