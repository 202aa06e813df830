#include "golden.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/error.h"

namespace speechface::testing {
namespace fs = std::filesystem;

fs::path golden_diff_dir() { return fs::path(SPEECHFACE_BINARY_DIR) / "golden-diffs"; }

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

std::string Comparison::summary() const {
  char s[128];
  std::snprintf(s, sizeof s, "max error %.5f, %.4f %% of pixels over the fail threshold", max_error, fail_percent);
  return s;
}

Comparison compare_images(const fs::path& rendered, const fs::path& reference, const Thresholds& t,
                          const fs::path& diff_dir, const std::string& label) {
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
    fs::create_directories(diff_dir);
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
    diff.write((diff_dir / (label + "_" + rendered.stem().string() + ".diff.exr")).string());
  }
  return c;
}

void expect_matches_goldens(const fs::path& rendered_dir, const fs::path& case_dir, const std::string& label) {
  const bool bless = std::getenv("SPEECHFACE_BLESS") && std::string(std::getenv("SPEECHFACE_BLESS")) == "1";
  const Thresholds t = thresholds_for(case_dir);
  const fs::path diffs = golden_diff_dir();
  int compared = 0;
  for (const auto& e : fs::directory_iterator(rendered_dir)) {
    if (e.path().extension() != ".exr") continue;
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
        std::printf("bless %s/%s: was %s\n", label.c_str(), stem.c_str(), compare_images(rendered, target, t, diffs, label).summary().c_str());
      } else {
        std::printf("bless %s/%s: new reference\n", label.c_str(), stem.c_str());
      }
      fs::create_directories(target.parent_path());
      fs::copy_file(rendered, target, fs::copy_options::overwrite_existing);
      continue;
    }
    ASSERT_FALSE(refs.empty()) << label << ": no reference for " << stem
                               << " (run tools/bless-goldens after checking the render)";
    std::string report;
    bool any = false;
    for (const fs::path& ref : refs) {
      const Comparison c = compare_images(rendered, ref, t, diffs, label);
      report += "\n  vs " + ref.filename().string() + ": " + c.summary();
      any = any || c.passed;
    }
    EXPECT_TRUE(any) << label << "/" << stem << " matches no reference:" << report << "\n  diff images in "
                     << diffs;
    ++compared;
  }
  if (!bless) {
    EXPECT_GT(compared, 0) << "the case rendered no frames";
  }
}

}  // namespace speechface::testing
