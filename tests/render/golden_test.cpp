// Golden-image render tests, OSL-testsuite style: every tests/render/<case>/ holds a
// scene.toml and ref/*.exr. The case renders on this machine's Vulkan device (lavapipe
// in CI) and each frame is compared with its references through OpenImageIO:
// a channel value differing by more than `fail` fails its pixel, the case fails when
// more than `failpercent` % of pixels fail or any value differs by more than
// `hardfail`. Several references per frame are allowed (ref/NAME.exr, ref/NAME.*.exr:
// other drivers); a case may loosen thresholds in compare.toml, with a reason.
// SPEECHFACE_BLESS=1 re-blesses the references (tools/bless-goldens) and prints what changed.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "fixtures/makehuman_rig.h"
#include "render/exr.h"
#include "render/render_job.h"
#include "scene/scene_file.h"
#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {

const fs::path kCases = fs::path(SPEECHFACE_SOURCE_DIR) / "tests" / "render";
const fs::path kDiffs = fs::path(SPEECHFACE_BINARY_DIR) / "golden-diffs";

struct Thresholds {
  double fail = 0.004, failpercent = 0.02, hardfail = 0.01;
};

Thresholds thresholds_for(const fs::path& case_dir) {
  Thresholds t;
  const fs::path file = case_dir / "compare.toml";
  if (!fs::exists(file)) return t;
  const toml::table table = toml::parse_file(file.string());
  if (!table.contains("reason"))
    throw Error(FileLoc{file.string()}, "a case that loosens its thresholds must say why (reason = \"...\")");
  t.fail = table["fail"].value_or(t.fail);
  t.failpercent = table["failpercent"].value_or(t.failpercent);
  t.hardfail = table["hardfail"].value_or(t.hardfail);
  return t;
}

struct Comparison {
  double max_error = 0.0, fail_percent = 0.0;
  bool passed = false;
  std::string summary() const {
    char s[128];
    std::snprintf(s, sizeof s, "max error %.5f, %.4f %% of pixels over the fail threshold", max_error, fail_percent);
    return s;
  }
};

// Colour-like channels through OIIO's compare; depth relative (1e-3), ids exactly.
Comparison compare(const fs::path& rendered, const fs::path& reference, const Thresholds& t) {
  OIIO::ImageBuf a(rendered.string()), b(reference.string());
  if (!a.read() || !b.read()) throw Error("cannot read " + rendered.string() + " or " + reference.string());
  const OIIO::ImageSpec& sa = a.spec();
  const OIIO::ImageSpec& sb = b.spec();
  Comparison c;
  if (sa.width != sb.width || sa.height != sb.height || sa.channelnames != sb.channelnames) return c;
  const double pixels = static_cast<double>(sa.width) * sa.height;
  std::vector<char> failed(static_cast<size_t>(pixels), 0);
  std::vector<float> pa(static_cast<size_t>(pixels)), pb(pa.size());
  for (int ch = 0; ch < sa.nchannels; ++ch) {
    OIIO::ROI roi = a.roi();
    roi.chbegin = ch;
    roi.chend = ch + 1;
    a.get_pixels(roi, OIIO::TypeDesc::FLOAT, pa.data());
    b.get_pixels(roi, OIIO::TypeDesc::FLOAT, pb.data());
    const std::string& name = sa.channelnames[static_cast<size_t>(ch)];
    for (size_t i = 0; i < pa.size(); ++i) {
      double err = std::abs(static_cast<double>(pa[i]) - pb[i]);
      if (name == "Z") err /= std::max(1.0, std::abs(static_cast<double>(pb[i]))) * 0.25;  // 1e-3 relative ~ 0.004
      if (name == "id") err = pa[i] == pb[i] ? 0.0 : t.fail * 2;  // a wrong object fails the pixel, not hard
      if (name != "id") c.max_error = std::max(c.max_error, err);
      if (err > t.fail) failed[i] = 1;
    }
  }
  size_t n_failed = 0;
  for (char f : failed) n_failed += static_cast<size_t>(f);
  c.fail_percent = 100.0 * static_cast<double>(n_failed) / pixels;
  c.passed = c.fail_percent <= t.failpercent && c.max_error <= t.hardfail;
  if (!c.passed) {
    fs::create_directories(kDiffs);
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
    diff.write((kDiffs / (rendered.parent_path().parent_path().filename().string() + "_" +
                          rendered.stem().string() + ".diff.exr"))
                   .string());
  }
  return c;
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  if (!fs::is_directory(kCases)) return names;
  for (const auto& e : fs::directory_iterator(kCases))
    if (fs::exists(e.path() / "scene.toml")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The rig every case uses, built once per process from the real MakeHuman head.
const fs::path& rig_dir(const fs::path& data) {
  static testing::TempDir dir;
  static bool built = false;
  if (!built) {
    rig::write_rig(dir.path() / "rig", testing::makehuman_head_rig(data));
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

  const bool bless = std::getenv("SPEECHFACE_BLESS") && std::string(std::getenv("SPEECHFACE_BLESS")) == "1";
  const Thresholds t = thresholds_for(case_dir);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(work / "out")) {
    const fs::path rendered = e.path();
    const std::string stem = rendered.stem().string();
    std::vector<fs::path> refs;
    if (fs::is_directory(case_dir / "ref"))
      for (const auto& r : fs::directory_iterator(case_dir / "ref")) {
        const std::string name = r.path().filename().string();
        if (name == stem + ".exr" || (name.rfind(stem + ".", 0) == 0 && r.path().extension() == ".exr"))
          refs.push_back(r.path());
      }
    std::sort(refs.begin(), refs.end());
    if (bless) {
      const fs::path target = case_dir / "ref" / (stem + ".exr");
      if (fs::exists(target)) {
        std::printf("bless %s/%s: was %s\n", GetParam().c_str(), stem.c_str(), compare(rendered, target, t).summary().c_str());
      } else {
        std::printf("bless %s/%s: new reference\n", GetParam().c_str(), stem.c_str());
      }
      fs::create_directories(target.parent_path());
      fs::copy_file(rendered, target, fs::copy_options::overwrite_existing);
      continue;
    }
    ASSERT_FALSE(refs.empty()) << GetParam() << ": no reference for " << stem
                               << " (run tools/bless-goldens after checking the render)";
    std::string report;
    bool any = false;
    for (const fs::path& ref : refs) {
      const Comparison c = compare(rendered, ref, t);
      report += "\n  vs " + ref.filename().string() + ": " + c.summary();
      any = any || c.passed;
    }
    EXPECT_TRUE(any) << GetParam() << "/" << stem << " matches no reference:" << report << "\n  diff images in "
                     << kDiffs;
    ++compared;
  }
  if (!bless) {
    EXPECT_GT(compared, 0) << "the case rendered no frames";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace speechface
