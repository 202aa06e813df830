// Helpers shared by every test program: temporary folders, the ../shared data folder,
// and the rule for GPU tests (skip on a developer machine without Vulkan, fail in CI).
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"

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

// A glTF character written for a test (character/, render/): a 5 x 5 grid, 80 mm square facing
// +z, skinned to a root bone and below its mouth line to a "Jaw" bone at (0, 10, -20) mm whose
// child "teeth_lower" holds the bottom row; one morph target named `target` (moving the lower
// rows down). Written as FOLDER/jaw_TARGET.gltf.
std::filesystem::path write_skinned_jaw_gltf(const std::filesystem::path& folder, const std::string& target);

// True when CI=true: missing prerequisites are failures there, not skips.
bool in_ci();

// The message of the speechface::Error that `f` throws, or "(no error)".
std::string error_message(const std::function<void()>& f);

// Pearson's correlation of two equally long series (the lip-opening and jaw measures).
double pearson(const std::vector<double>& a, const std::vector<double>& b);

// A T made with no arguments, or null with the Error's message in *why: a Vulkan
// context on a machine without a device, for SPEECHFACE_REQUIRE to skip or fail on.
template <class T>
std::unique_ptr<T> try_create(std::string* why) {
  try {
    return std::make_unique<T>();
  } catch (const Error& e) {
    *why = e.what();
    return nullptr;
  }
}

}  // namespace speechface::testing

// Skips the test with a message naming what is missing, or fails it under CI.
#define SPEECHFACE_REQUIRE(condition, what)                               \
  do {                                                                    \
    if (!(condition)) {                                                   \
      if (::speechface::testing::in_ci()) FAIL() << "CI=true and " << what; \
      GTEST_SKIP() << what;                                               \
    }                                                                     \
  } while (0)

// The data folder, or skip with a message; under CI (CI=true), which has ../shared beside
// the clone, a missing folder fails instead, so a real-data test never passes vacuously.
#define SPEECHFACE_REQUIRE_SHARED_DATA(var)                                              \
  const std::filesystem::path var = ::speechface::testing::shared_data_dir();           \
  if (var.empty()) {                                                                     \
    if (::speechface::testing::in_ci()) FAIL() << "CI=true and ../shared/data is missing"; \
    GTEST_SKIP() << "../shared/data is missing: real-data test skipped";                 \
  }                                                                                      \
  static_assert(true, "")
