// Scene TOML, parsed from memory as `speechface render` reads it (paths are not opened).
// A scene that parses must also hold to docs/reliability.md's limits (issue 35): the
// semantic checks below abort on one that does not, so the fuzzer hunts for values that
// slip past the parser as well as for crashes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <glm/glm.hpp>

#include "core/text_fields.h"
#include "fuzz_input.h"
#include "scene/scene_file.h"

namespace {
void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "finding: a parsed scene breaks a limit: %s\n", what);
  std::abort();
}
bool finite_within(glm::vec3 v, float lo, float hi) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) return false;
  return true;
}
bool plain_name(const std::string& s) { return !speechface::text::has_control_character(s); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace speechface;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  return fuzz::expect_clear_errors([&] {
    const scene::Scene s = scene::parse_scene(text, "/fuzz/scene.toml");
    const scene::OutputSettings& o = s.output;
    require(o.pattern.find('/') == std::string::npos && o.pattern.find("..") == std::string::npos, "pattern leaves the folder");
    require(o.pattern.size() > 4 && o.pattern.ends_with(".exr"), "pattern is not an .exr name");
    require(o.preview.empty() || o.preview.extension() == ".mp4", "preview is not .mp4");
    require(o.contact_sheet.empty() || o.contact_sheet.extension() == ".png", "contact sheet is not .png");
    require(plain_name(o.folder.string()) && plain_name(s.head.rig.string()) && plain_name(s.environment.string()),
            "a control character in a path");
    require(static_cast<long>(s.render.width) * s.render.height <= scene::kMaxFramePixels, "too many pixels");
    require(o.last_frame <= scene::kMaxFrame && o.first_frame <= scene::kMaxFrame, "frame out of range");
    require(o.contact_sheet_columns * o.contact_sheet_tile_width <= scene::kMaxSheetSide, "contact sheet too wide");
    if (s.camera_given) {
      const glm::vec3 view = s.camera.target - s.camera.position;
      require(glm::length(glm::cross(glm::normalize(view), glm::normalize(s.camera.up))) > 1e-4f, "degenerate up");
      require(s.camera.far_clip > s.camera.near_clip, "far <= near");
    }
    for (const scene::Light& l : s.lights) {
      require(finite_within(l.colour, 0, 100) && finite_within(l.direction, -1e6f, 1e6f), "light out of range");
      require(std::isfinite(l.intensity) && l.intensity >= 0 && l.intensity <= 1e12f, "light intensity");
    }
    require(finite_within(s.render.background, 0, 1e4f) && finite_within(s.render.ambient, 0, 1e3f), "background");
    for (const float w : s.animation.constant.weights) require(std::abs(w) <= scene::kMaxFaceWeight, "weight");
    for (const auto& [name, m] : s.head.materials) require(finite_within(m.base_colour, 0, 1), "material colour");
  });
}
