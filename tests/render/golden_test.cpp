// Golden-image render tests: every tests/render/<case>/ holds a scene.toml and ref/*.exr.
// The case renders on this machine's Vulkan device (lavapipe in CI) with the real
// MakeHuman head rig and each frame is compared with its references (tests/golden.h:
// thresholds, other drivers' references, compare.toml, SPEECHFACE_BLESS=1).
#include <gtest/gtest.h>

#include <algorithm>

#include "fixtures/makehuman_rig.h"
#include "golden.h"
#include "render/render_job.h"
#include "scene/scene_file.h"
#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {

const fs::path kCases = fs::path(SPEECHFACE_SOURCE_DIR) / "tests" / "render";

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  if (!fs::is_directory(kCases)) return names;
  for (const auto& e : fs::directory_iterator(kCases))
    if (fs::exists(e.path() / "scene.toml")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The rig every case uses, built once per process from the real MakeHuman head, and the
// shipped characters beside it.
const fs::path& rig_dir(const fs::path& data) {
  static testing::TempDir dir;
  static bool built = false;
  if (!built) {
    head::write_rig(dir.path() / "rig", testing::makehuman_head_rig(data));
    // The shipped character rigs too, for cases of a user's own character (rig = "../characters/...").
    fs::create_directory_symlink(fs::path(SPEECHFACE_SOURCE_DIR) / "assets/characters", dir.path() / "characters");
    built = true;
  }
  return dir.path();
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesItsReferences) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  std::unique_ptr<vk::Context> probe = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
  probe.reset();

  const fs::path case_dir = kCases / GetParam();
  const fs::path work = rig_dir(data) / GetParam();
  fs::create_directories(work);
  // The scene and its inputs (an environment map, say) beside the shared rig folder.
  for (const auto& f : fs::directory_iterator(case_dir))
    if (f.is_regular_file()) fs::copy_file(f.path(), work / f.path().filename(), fs::copy_options::overwrite_existing);
  scene::Scene scene = scene::load_scene(work / "scene.toml");  // rig = "../rig/rig.json"
  render::RenderJobOptions options;
  options.out = work / "out";
  options.quiet = true;
  render::run_render_job(scene, options);

  testing::expect_matches_goldens(work / "out", case_dir, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace speechface
