#include "arkit/arkit_track.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>
#include <utility>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_header.h"
#include "core/file.h"
#include "core/shape_names.h"
#include "core/text_fields.h"

namespace speechface::arkit {
namespace {
using nlohmann::json;
constexpr const char* kFormat = "speechface-arkit";

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

// SMPTE-style HH:MM:SS:FF and Live Link Face's sub-frame part (.mmm, 0 here: every row is
// on a frame).
std::string timecode(size_t frame, double fps) {
  const long per_second = std::max(1L, std::lround(fps));
  const long seconds = static_cast<long>(static_cast<double>(frame) / fps);
  const long ff = static_cast<long>(frame) - std::lround(static_cast<double>(seconds) * fps);
  char text[96];
  std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld:%02ld.000", seconds / 3600, seconds / 60 % 60, seconds % 60,
                std::clamp(ff, 0L, per_second - 1));
  return text;
}

}  // namespace

const std::vector<std::string>& live_link_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"Timecode", "BlendShapeCount"};
    for (const std::string& n : arkit_shape_names()) c.push_back(capitalised(n));
    for (const char* r : {"HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw",
                          "RightEyePitch", "RightEyeRoll"})
      c.push_back(r);
    return c;
  }();
  return columns;
}

std::string live_link_csv(const ArkitTrack& track) {
  std::string out;
  for (size_t i = 0; i < live_link_columns().size(); ++i) out += (i ? "," : "") + live_link_columns()[i];
  out += "\n";
  const size_t count = live_link_columns().size() - 2;  // 61: the shapes and the rotations
  char number[32];
  for (size_t t = 0; t < track.frames.size(); ++t) {
    const ArkitFrame& f = track.frames[t];
    out += timecode(t, track.fps) + "," + std::to_string(count);
    auto put = [&](float v) {
      std::snprintf(number, sizeof number, ",%.6g", static_cast<double>(v));
      out += number;
    };
    for (float w : f.arkit) put(w);
    for (float v : {0.0f, 0.0f, 0.0f, f.left_eye_yaw, f.left_eye_pitch, 0.0f, f.right_eye_yaw, f.right_eye_pitch, 0.0f}) put(v);
    out += "\n";
  }
  return out;
}

void write_live_link_csv(const std::filesystem::path& path, const ArkitTrack& track) {
  write_file_atomic(path, live_link_csv(track));
}

void write_arkit_json(const std::filesystem::path& path, const ArkitTrack& track) {
  auto priors = [](const SolvePriors& p) {
    return json{{"l2", p.l2}, {"l1", p.l1}, {"symmetry", p.symmetry}, {"temporal", p.temporal}};
  };
  json j = {{"format", kFormat},
            {"version", 1},
            {"fps", track.fps},
            {"arkit_names", arkit_shape_names()},
            {"viseme_names", oculus_viseme_names()},
            {"priors", {{"arkit", priors(track.priors)}, {"visemes", priors(track.viseme_priors)},
                        {"chosen_by", "5-fold cross-validation over the fit points on faces of the model's range; "
                                      "temporal: leaving every other frame out"},
                        {"held_out_rms_mm", track.prior_held_out_rms_mm},
                        {"unregularised_held_out_rms_mm", track.unregularised_held_out_rms_mm}}},
            {"frames", json::array()}};
  for (const ArkitFrame& f : track.frames)
    j["frames"].push_back({{"arkit", f.arkit},
                           {"visemes", f.visemes},
                           {"eyes", {{"left_yaw", f.left_eye_yaw}, {"left_pitch", f.left_eye_pitch},
                                     {"right_yaw", f.right_eye_yaw}, {"right_pitch", f.right_eye_pitch}}},
                           {"marker_residual_mm", f.marker_residual_mm},
                           {"lip_residual_mm", f.lip_residual_mm}});
  write_file_atomic(path, j.dump(1) + "\n");
}

namespace {
ArkitTrack arkit_json_track(const std::filesystem::path& path, const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  check_json_header(path, j, kFormat, 1);
  ArkitTrack track;
  if (!j.contains("fps") || !j["fps"].is_number() || !(j["fps"].get<double>() >= 1.0 && j["fps"].get<double>() <= 1000.0))
    fail_in_file(path, "\"fps\" must be a number within 1..1000");
  track.fps = j["fps"].get<double>();
  if (j.value("arkit_names", json::array()) != json(arkit_shape_names()))
    fail_in_file(path, "\"arkit_names\" must list ARKit's 52 shapes in Live Link Face's order");
  if (!j.contains("frames") || !j["frames"].is_array()) fail_in_file(path, "no \"frames\" array");
  for (size_t t = 0; t < j["frames"].size(); ++t) {
    const json& f = j["frames"][t];
    const std::string where = "frame " + std::to_string(t) + ": ";
    ArkitFrame frame;
    auto weights = [&](const char* key, auto& out) {
      if (!f.is_object() || !f.contains(key) || !f[key].is_array() || f[key].size() != out.size())
        fail_in_file(path, where + "\"" + key + "\" must hold " + std::to_string(out.size()) + " numbers");
      for (size_t i = 0; i < out.size(); ++i) {
        const json& v = f[key][i];
        if (!v.is_number() || !(v.get<double>() >= 0.0 && v.get<double>() <= 1.0))
          fail_in_file(path, where + "\"" + key + "\"[" + std::to_string(i) + "] must be a number within 0..1");
        out[i] = v.get<float>();
      }
    };
    weights("arkit", frame.arkit);
    if (f.contains("visemes")) weights("visemes", frame.visemes);
    track.frames.push_back(frame);
  }
  return track;
}
}  // namespace

ArkitTrack read_arkit_json(const std::filesystem::path& path) {
  return arkit_json_track(path, read_file(path, "the ARKit track", kMaxAnimationFileBytes));
}

namespace {
constexpr std::string_view kLiveLinkStart = "Timecode,BlendShapeCount";

// HH:MM:SS:FF (Live Link Face adds .mmm): the whole seconds and the frame within the second.
// Each part within its range (hours below 100,000, minutes and seconds below 60, frames below
// 1000, the JSON track's fps limit), so no timecode overflows or sets an absurd rate.
bool read_timecode(std::string_view field, long& seconds, long& frame) {
  const std::string_view tc = field.substr(0, field.find('.'));
  const std::vector<std::string_view> parts = text::split_fields(tc, ':');
  if (parts.size() != 4) return false;
  constexpr long kBelow[4] = {100000, 60, 60, 1000};
  long v[4];
  for (int i = 0; i < 4; ++i) {
    const std::optional<long> n = text::parse_long(parts[static_cast<size_t>(i)]);
    if (!n || *n < 0 || *n >= kBelow[i]) return false;
    v[i] = *n;
  }
  seconds = v[0] * 3600 + v[1] * 60 + v[2];
  frame = v[3];
  return true;
}

ArkitTrack live_link_track(const std::filesystem::path& path, std::string_view text) {
  text = text::strip_bom(text);
  // The lines that hold something, each with its number in the file (blank ones skipped).
  const std::vector<std::string_view> all = text::split_fields(text, '\n');
  std::vector<std::pair<size_t, std::string_view>> lines;
  for (size_t i = 0; i < all.size(); ++i)
    if (!text::trim(all[i]).empty()) lines.emplace_back(i + 1, text::trim(all[i]));
  if (lines.empty()) fail_in_file(path, "empty: expected Live Link Face's header (Timecode,BlendShapeCount,...)");
  const std::vector<std::string_view> header = text::split_fields(lines[0].second, ',');
  // Each ARKit shape's column, by name in any of the spellings rigs use (EyeBlinkLeft, eyeBlink_L).
  std::array<int, 52> shape_column;
  shape_column.fill(-1);
  int left_yaw = -1, left_pitch = -1, right_yaw = -1, right_pitch = -1;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string name(text::trim(header[c]));
    if (name == "LeftEyeYaw") left_yaw = static_cast<int>(c);
    if (name == "LeftEyePitch") left_pitch = static_cast<int>(c);
    if (name == "RightEyeYaw") right_yaw = static_cast<int>(c);
    if (name == "RightEyePitch") right_pitch = static_cast<int>(c);
    if (const std::optional<std::string> canonical = canonical_shape_name(name)) {
      const auto& names = arkit_shape_names();
      const auto it = std::find(names.begin(), names.end(), *canonical);
      if (it != names.end()) shape_column[static_cast<size_t>(it - names.begin())] = static_cast<int>(c);
    }
  }
  std::vector<std::string> missing;
  for (size_t i = 0; i < shape_column.size(); ++i)
    if (shape_column[i] < 0) missing.push_back(capitalised(arkit_shape_names()[i]));
  if (!missing.empty())
    fail_in_file(path, "line " + std::to_string(lines[0].first) + ": Live Link Face's header has all 52 ARKit shapes; missing " +
                           text::join(missing, ", "));
  ArkitTrack track;
  long first_second = -1, last_second = -1, top_frame = 0;
  for (size_t l = 1; l < lines.size(); ++l) {
    const std::string where = "line " + std::to_string(lines[l].first) + ": ";
    const std::vector<std::string_view> fields = text::split_fields(lines[l].second, ',');
    if (fields.size() != header.size())
      fail_in_file(path, where + std::to_string(fields.size()) + " fields where the header has " + std::to_string(header.size()));
    long second = 0, frame_in_second = 0;
    if (!read_timecode(text::trim(fields[0]), second, frame_in_second))
      fail_in_file(path, where + "the timecode \"" + std::string(fields[0]) +
                             "\" is not HH:MM:SS:FF[.mmm] (minutes and seconds 0-59, frames 0-999)");
    if (first_second < 0) first_second = second;
    last_second = second;
    top_frame = std::max(top_frame, frame_in_second);
    ArkitFrame f;
    auto number = [&](int column, double lo, double hi) {
      const std::optional<double> v = text::parse_double(fields[static_cast<size_t>(column)]);
      if (!v || !(*v >= lo && *v <= hi))
        fail_in_file(path, where + std::string(text::trim(header[static_cast<size_t>(column)])) + ": \"" +
                               std::string(fields[static_cast<size_t>(column)]) + "\" is not a number within " +
                               text::format_exact(lo) + ".." + text::format_exact(hi));
      return static_cast<float>(*v);
    };
    for (size_t i = 0; i < shape_column.size(); ++i) f.arkit[i] = number(shape_column[i], 0.0, 1.0);
    // Eye rotations in radians, as Live Link Face writes them (a quarter turn is past any eye).
    for (auto [column, out] : {std::pair{left_yaw, &f.left_eye_yaw}, std::pair{left_pitch, &f.left_eye_pitch},
                               std::pair{right_yaw, &f.right_eye_yaw}, std::pair{right_pitch, &f.right_eye_pitch}})
      if (column >= 0) *out = number(column, -1.5707963, 1.5707963);
    track.frames.push_back(f);
  }
  if (track.frames.empty()) fail_in_file(path, "no frames after the header");
  // The rate: frames count 0 .. fps-1 within each second, so a track that reaches into a
  // second whole second shows it; a shorter one cannot say, and a guess would time it wrong.
  if (last_second - first_second < 1 || top_frame < 1)
    fail_in_file(path, "its timecodes span less than a second, too little to tell the frame rate from");
  track.fps = static_cast<double>(top_frame + 1);
  return track;
}
}  // namespace

ArkitTrack read_live_link_csv(const std::filesystem::path& path) {
  return live_link_track(path, read_file(path, "the Live Link Face CSV", kMaxAnimationFileBytes));
}

scene::Animation with_shapes(scene::Animation anim, const ArkitTrack& track) {
  if (track.frames.size() != anim.frames.size())
    throw Error("the ARKit track has " + std::to_string(track.frames.size()) + " frames, the animation " +
                std::to_string(anim.frames.size()));
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    const ArkitFrame& f = track.frames[n];
    std::vector<float>& shapes = anim.frames[n].shapes;
    shapes.assign(f.arkit.begin(), f.arkit.end());
    shapes.insert(shapes.end(), f.visemes.begin(), f.visemes.end());
  }
  anim.has_shapes = true;
  return anim;
}

ArkitTrack solve_on_head(const scene::Animation& anim, const std::filesystem::path& head_folder, const head::Rig* driven) {
  const ArkitHead head = load_arkit_head(head_folder);
  if (anim.components != head.rig.components)
    throw Error("the animation has " + std::to_string(anim.components) + " face components but " +
                (head_folder / "rig").string() + " was built for " + std::to_string(head.rig.components) +
                " (`speechface rig build` with the animation's model)");
  return solve_arkit(head, anim, driven);
}

ArkitTrack read_or_solve_track(const std::filesystem::path& anim, const std::filesystem::path& head_folder,
                               const head::Rig* driven) {
  // Read once, told apart by content: a track is used as it is, an animation solved.
  if (anim.extension() == ".json" || anim.extension() == ".csv") {
    const std::string text = read_file(anim, "the animation", kMaxAnimationFileBytes);
    if (anim.extension() == ".json" && text.find(std::string("\"") + kFormat + "\"") != std::string::npos)
      return arkit_json_track(anim, text);
    if (anim.extension() == ".csv" && text::strip_bom(text).substr(0, kLiveLinkStart.size()) == kLiveLinkStart)
      return live_link_track(anim, text);
  }
  return solve_on_head(scene::read_animation(anim), head_folder, driven);
}

ArkitTrack write_solved_track(const std::filesystem::path& out, std::string format, const scene::Animation& anim,
                              const std::filesystem::path& head_folder) {
  if (format.empty()) format = out.extension() == ".csv" ? "arkit-csv" : "arkit-json";
  if (format != "arkit-csv" && format != "arkit-json")
    throw Error(out.string() + ": unknown ARKit format '" + format + "' (expected arkit-csv or arkit-json)");
  ArkitTrack track = solve_on_head(anim, head_folder);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  if (format == "arkit-csv")
    write_live_link_csv(out, track);
  else
    write_arkit_json(out, track);
  return track;
}

TrackFit track_fit(const ArkitTrack& track) {
  TrackFit fit;
  for (const ArkitFrame& f : track.frames) {
    fit.marker_mean_mm += f.marker_residual_mm, fit.lip_mean_mm += f.lip_residual_mm;
    fit.marker_worst_mm = std::max(fit.marker_worst_mm, static_cast<double>(f.marker_residual_mm));
  }
  const double n = std::max<double>(1.0, static_cast<double>(track.frames.size()));
  fit.marker_mean_mm /= n, fit.lip_mean_mm /= n;
  return fit;
}

}  // namespace speechface::arkit
