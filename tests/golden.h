// Golden-image comparison, OSL-testsuite style, shared by the render goldens and the e2e
// tests: each rendered frame NAME.exr is compared with CASE/ref/NAME.exr (and
// CASE/ref/NAME.*.exr, references from other drivers) through OpenImageIO. A channel value
// differing by more than `fail` fails its pixel; a frame fails when more than
// `failpercent` % of pixels fail or any value differs by more than `hardfail`. A case may
// loosen the thresholds in CASE/compare.toml, with a reason. SPEECHFACE_BLESS=1 re-blesses
// the references instead (tools/bless-goldens) and prints what changed.
#pragma once
#include <filesystem>
#include <string>

namespace speechface::testing {

struct Thresholds {
  double fail = 0.004, failpercent = 0.02, hardfail = 0.01;
};
Thresholds thresholds_for(const std::filesystem::path& case_dir);  // compare.toml or defaults

struct Comparison {
  double max_error = 0.0, fail_percent = 0.0;
  bool passed = false;
  std::string summary() const;
};
// Colour-like channels by value; depth relative (1e-3), ids exactly. A failed comparison
// leaves a diff image in diff_dir named after `label` and the frame.
Comparison compare_images(const std::filesystem::path& rendered, const std::filesystem::path& reference,
                          const Thresholds& t, const std::filesystem::path& diff_dir, const std::string& label);

// GoogleTest expectations: every EXR in `rendered_dir` matches one of its references in
// case_dir/ref (or is blessed there). `label` names the case in messages and diff files.
void expect_matches_goldens(const std::filesystem::path& rendered_dir, const std::filesystem::path& case_dir,
                            const std::string& label);

// Where diff images go: the build tree's golden-diffs/.
std::filesystem::path golden_diff_dir();

}  // namespace speechface::testing
