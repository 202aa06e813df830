// Helpers shared by every test program: temporary folders, the ../shared data folder,
// and the rule for GPU tests (skip on a developer machine without Vulkan, fail in CI).
#pragma once
#include <filesystem>
#include <string>

namespace speechface::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// ../shared/data beside the project (SPEECHFACE_SHARED overrides); empty when missing.
std::filesystem::path shared_data_dir();

// True when CI=true: missing prerequisites are failures there, not skips.
bool in_ci();

}  // namespace speechface::testing

// Skips the test with a message naming what is missing, or fails it under CI.
#define SPEECHFACE_REQUIRE(condition, what)                               \
  do {                                                                    \
    if (!(condition)) {                                                   \
      if (::speechface::testing::in_ci()) FAIL() << "CI=true and " << what; \
      GTEST_SKIP() << what;                                               \
    }                                                                     \
  } while (0)

// The data folder, or skip (never fail: CI has ../shared beside the clone).
#define SPEECHFACE_REQUIRE_SHARED_DATA(var)                                              \
  const std::filesystem::path var = ::speechface::testing::shared_data_dir();           \
  if (var.empty()) {                                                                     \
    GTEST_SKIP() << "../shared/data is missing: real-data test skipped";                 \
  }                                                                                      \
  static_assert(true, "")
