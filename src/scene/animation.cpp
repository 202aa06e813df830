#include "scene/animation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/file.h"
#include "core/shape_names.h"
#include "core/error.h"
#include "core/json_header.h"
#include "core/text_fields.h"
#include "core/toml_place.h"

namespace speechface::scene {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFormat = "speechface-anim";
constexpr int kVersion = 1;

// The eye channels as files write them (gaze in degrees) and where each lives in EyeState.
struct EyeChannel {
  const char* name;
  float EyeState::*field;
  double file_per_unit;  // file value = field * file_per_unit
  int lo, hi;            // the range a file may hold: a lid beyond shut or a gaze beyond the eye's reach is broken
};
constexpr EyeChannel kEyeChannels[] = {
    {"blink_left", &EyeState::blink_left, 1.0, 0, 1},
    {"blink_right", &EyeState::blink_right, 1.0, 0, 1},
    {"gaze_yaw_degrees", &EyeState::gaze_yaw_radians, 180.0 / kPi, -60, 60},
    {"gaze_pitch_degrees", &EyeState::gaze_pitch_radians, 180.0 / kPi, -60, 60},
    {"brow_raise_left", &EyeState::brow_raise_left, 1.0, 0, 1},
    {"brow_raise_right", &EyeState::brow_raise_right, 1.0, 0, 1},
};

void check_eye_value(const EyeChannel& c, double v, const std::function<void(const std::string&)>& fail) {
  if (!(v >= c.lo && v <= c.hi))
    fail(std::string("channel ") + c.name + " = " + std::to_string(v) + " (expected " + std::to_string(c.lo) + ".." +
         std::to_string(c.hi) + ")");
}

const EyeChannel* find_eye_channel(const std::string& name) {
  for (const EyeChannel& c : kEyeChannels)
    if (name == c.name) return &c;
  return nullptr;
}

// A file's shape name (any spelling canonical_shape_name knows) as its index in
// named_shape_names(), or -1.
int shape_index(const std::string& name) {
  const std::optional<std::string> canonical = canonical_shape_name(name);
  return canonical ? named_shape_index(*canonical) : -1;
}

// A shape's weight is a share of the rig's own shape: 0 (rest) .. 1 (the full shape).
void check_shape_value(const std::string& name, double v, const std::function<void(const std::string&)>& fail) {
  if (!(v >= 0.0 && v <= 1.0)) fail("shape " + name + " = " + std::to_string(v) + " (expected 0..1)");
}

// The numbers every animation holds to, whatever wrote it (issue 35): a frame rate a render
// can reach, weights and angles that keep the morph finite.
Animation parse_json_checked(const std::filesystem::path& path, const std::string& text);

void check_rate(const std::filesystem::path& path, double fps, const std::string& where) {
  if (!(fps >= kMinAnimationFps && fps <= kMaxAnimationFps))
    fail_in_file(path, where + "a frame rate of " + std::to_string(fps) + " fps (expected " +
                           std::to_string(static_cast<int>(kMinAnimationFps)) + ".." +
                           std::to_string(static_cast<int>(kMaxAnimationFps)) + ")");
}
void check_face(const FaceState& s, const std::function<void(const std::string&)>& fail) {
  for (size_t k = 0; k < s.weights.size(); ++k)
    if (!(std::abs(s.weights[k]) <= kMaxFaceWeight))
      fail("weight " + std::to_string(k + 1) + " = " + std::to_string(s.weights[k]) + " (expected a finite number within +-" +
           std::to_string(static_cast<int>(kMaxFaceWeight)) + ")");
  if (!(std::abs(s.jaw_radians * 180.0 / kPi) <= kMaxJawDegrees))
    fail("jaw_degrees = " + std::to_string(s.jaw_radians * 180.0 / kPi) + " (expected a finite angle within +-" +
         std::to_string(static_cast<int>(kMaxJawDegrees)) + ")");
}

Animation parse_json(const std::filesystem::path& path, const std::string& text) {
  try {
    return parse_json_checked(path, text);
  } catch (const nlohmann::json::exception& e) {  // a value of the wrong type: name what was read
    fail_in_file(path, std::string("a value of the wrong type (expected numbers for fps, components, weights, "
                                   "jaw_degrees and channels, a string for format): ") + e.what());
  }
}

Animation parse_json_checked(const std::filesystem::path& path, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of a double's range
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) fail_in_file(path, std::string("missing \"") + key + "\"");
    return j[key];
  };
  check_json_header(path, j, kFormat, kVersion, /*version_required=*/true);
  Animation a;
  if (!need("fps").is_number()) fail_in_file(path, "\"fps\": expected a number");
  if (!need("components").is_number_integer()) fail_in_file(path, "\"components\": expected a whole number");
  a.fps = need("fps").get<double>();
  check_rate(path, a.fps, "\"fps\": ");
  const long components = need("components").get<long>();
  if (components < 0 || components > kMaxComponents)
    fail_in_file(path, "\"components\": expected 0.." + std::to_string(kMaxComponents) + ", got " + std::to_string(components));
  a.components = static_cast<int>(components);
  const nlohmann::json& frames = need("frames");
  if (!frames.is_array()) fail_in_file(path, "\"frames\" must be an array");
  a.has_jaw = !frames.empty() && frames[0].contains("jaw_degrees");
  const bool eyes = !frames.empty() && frames[0].contains("channels");
  a.has_shapes = !frames.empty() && frames[0].contains("shapes");
  for (size_t i = 0; i < frames.size(); ++i) {
    const nlohmann::json& f = frames[i];
    FaceState s;
    // Keys that every frame has or none: a frame without them would silently read as 0.
    for (const auto& [key, first_has] :
         {std::pair{"jaw_degrees", a.has_jaw}, std::pair{"channels", eyes}, std::pair{"shapes", a.has_shapes}})
      if (f.contains(key) != first_has)
        fail_in_file(path, "frame " + std::to_string(i) + (first_has ? ": has no \"" : ": has \"") + key +
                               "\", unlike frame 0 (all frames or none)");
    if (!f.contains("weights") || !f["weights"].is_array() || f["weights"].size() != static_cast<size_t>(a.components))
      fail_in_file(path, "frame " + std::to_string(i) + ": expected " + std::to_string(a.components) + " weights");
    for (const auto& w : f["weights"]) {
      if (!w.is_number()) fail_in_file(path, "frame " + std::to_string(i) + ": weights: expected numbers, got " + w.dump());
      s.weights.push_back(static_cast<float>(w.get<double>()));
    }
    if (f.contains("jaw_degrees") && !f["jaw_degrees"].is_number())
      fail_in_file(path, "frame " + std::to_string(i) + ": jaw_degrees: expected a number");
    s.jaw_radians = static_cast<float>(f.value("jaw_degrees", 0.0) * kPi / 180.0);
    check_face(s, [&](const std::string& m) { fail_in_file(path, "frame " + std::to_string(i) + ": " + m); });
    if (f.contains("channels")) {
      const nlohmann::json& ch = f["channels"];
      const std::string where = "frame " + std::to_string(i) + ": ";
      if (!ch.is_object()) fail_in_file(path, where + "\"channels\" must be an object of name: value");
      for (const auto& [name, value] : ch.items()) {
        const EyeChannel* c = find_eye_channel(name);
        if (!c) fail_in_file(path, where + "unknown channel: " + expected_one_of(name, eye_channel_names()));
        if (!value.is_number()) fail_in_file(path, where + "channel " + name + ": expected a number");
        check_eye_value(*c, value.get<double>(), [&](const std::string& m) { fail_in_file(path, where + m); });
        s.eyes.*(c->field) = static_cast<float>(value.get<double>() / c->file_per_unit);
      }
      a.has_eyes = true;
    }
    if (f.contains("shapes")) {
      const nlohmann::json& sh = f["shapes"];
      const std::string where = "frame " + std::to_string(i) + ": ";
      if (!sh.is_object()) fail_in_file(path, where + "\"shapes\" must be an object of ARKit / Oculus name: weight");
      s.shapes.assign(named_shape_names().size(), 0.0f);
      for (const auto& [name, value] : sh.items()) {
        const int k = shape_index(name);
        if (k < 0) fail_in_file(path, where + "unknown shape: " + expected_one_of(name, named_shape_names()));
        if (!value.is_number()) fail_in_file(path, where + "shape " + name + ": expected a number");
        check_shape_value(name, value.get<double>(), [&](const std::string& m) { fail_in_file(path, where + m); });
        s.shapes[static_cast<size_t>(k)] = static_cast<float>(value.get<double>());
      }
    }
    a.frames.push_back(std::move(s));
  }
  return a;
}

Animation parse_csv(const std::filesystem::path& path, const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) fail_in_file(path, "empty animation file");
  ++line_no;
  const std::vector<std::string> header = split(line);
  if (header.size() < 2 || header[0] != "frame" || header[1] != "time")
    throw Error(FileLoc{path.string(), 1, 1}, "expected the header frame,time,w1..wK[,jaw_degrees]");
  Animation a;
  // frame, time, w1..wK, then optionally jaw_degrees and eye channels by name.
  size_t column = 2;
  while (column < header.size() && header[column] == "w" + std::to_string(column - 1)) ++column;
  a.components = static_cast<int>(column) - 2;
  int jaw_column = -1;
  std::vector<std::pair<size_t, const EyeChannel*>> eye_columns;
  std::vector<std::pair<size_t, int>> shape_columns;  // column, index in named_shape_names()
  for (; column < header.size(); ++column) {
    if (header[column] == "jaw_degrees" && jaw_column < 0) {
      jaw_column = static_cast<int>(column);
    } else if (const EyeChannel* c = find_eye_channel(header[column])) {
      eye_columns.emplace_back(column, c);
    } else if (const int k = shape_index(header[column]); k >= 0) {
      shape_columns.emplace_back(column, k);
    } else {
      std::vector<std::string> known = {"w" + std::to_string(a.components + 1), "jaw_degrees"};
      for (const std::string& n : eye_channel_names()) known.push_back(n);
      for (const std::string& n : named_shape_names()) known.push_back(n);
      throw Error(FileLoc{path.string(), 1, 1}, "unknown column: " + expected_one_of(header[column], known));
    }
  }
  a.has_jaw = jaw_column >= 0;
  a.has_eyes = !eye_columns.empty();
  a.has_shapes = !shape_columns.empty();
  std::vector<double> times;
  std::vector<int> lines;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      throw Error(FileLoc{path.string(), line_no, 1},
                  "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
    // Whole decimal numbers only: no "1.5x", no nan, inf or hex floats.
    auto number = [&](size_t cell, const char* what) {
      const std::optional<double> v = text::parse_double(cells[cell]);
      if (!v || !std::isfinite(*v))
        throw Error(FileLoc{path.string(), line_no, static_cast<int>(cell) + 1},
                    std::string("expected a finite decimal number for ") + what + ", got \"" + cells[cell] + "\"");
      return *v;
    };
    FaceState s;
    times.push_back(number(1, "time"));
    for (int k = 0; k < a.components; ++k) s.weights.push_back(static_cast<float>(number(2 + static_cast<size_t>(k), "a weight")));
    if (a.has_jaw) s.jaw_radians = static_cast<float>(number(static_cast<size_t>(jaw_column), "jaw_degrees") * kPi / 180.0);
    for (const auto& [col, c] : eye_columns) {
      const double v = number(col, c->name);
      check_eye_value(*c, v, [&](const std::string& m) { throw Error(FileLoc{path.string(), line_no, 1}, m); });
      s.eyes.*(c->field) = static_cast<float>(v / c->file_per_unit);
    }
    if (a.has_shapes) s.shapes.assign(named_shape_names().size(), 0.0f);
    for (const std::pair<size_t, int>& shape_column : shape_columns) {
      const size_t col = shape_column.first;  // a plain variable: clang's lambdas cannot capture bindings
      const double v = number(col, header[col].c_str());
      check_shape_value(header[col], v, [&](const std::string& m) { throw Error(FileLoc{path.string(), line_no, static_cast<int>(col) + 1}, m); });
      s.shapes[static_cast<size_t>(shape_column.second)] = static_cast<float>(v);
    }
    check_face(s, [&](const std::string& m) { throw Error(FileLoc{path.string(), line_no, 1}, m); });
    a.frames.push_back(std::move(s));
    lines.push_back(line_no);
  }
  // The rate from every time, not the first two: the rows must be evenly spaced (within a
  // tenth of a step, what rounding to milliseconds leaves of 30 or 60 fps).
  a.fps = 25.0;
  if (times.size() >= 2) {
    // Each step against the median step, so that one wrong row is the one named.
    std::vector<double> steps;
    for (size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    const double median = steps[steps.size() / 2];
    for (size_t i = 1; i < times.size(); ++i)
      if (!(median > 0 && std::abs(times[i] - times[i - 1] - median) <= 0.1 * median))
        throw Error(FileLoc{path.string(), lines[i], 1},
                    "time " + text::format_exact(times[i]) + " after " + text::format_exact(times[i - 1]) +
                        ": the rows must be evenly spaced in time (most steps are " + text::format_exact(median) + " s)");
    const double step = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    a.fps = 1.0 / step;
    check_rate(path, a.fps, "the times' step of " + text::format_exact(step) + " s gives ");
  }
  return a;
}

}  // namespace

Animation rest_animation(double seconds, double fps, int components) {
  Animation a;
  a.fps = fps;
  a.components = components;
  scene::FaceState rest;
  rest.weights.assign(static_cast<std::size_t>(std::max(0, components)), 0.0f);
  a.frames.assign(static_cast<std::size_t>(std::max(0L, std::lround(seconds * fps))), rest);
  return a;
}

const std::vector<std::string>& eye_channel_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const EyeChannel& c : kEyeChannels) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

float shape_share(const FaceState& face, const std::string& shape_name) {
  // A shape is driven by the channel of its name that is a share (0..1, unscaled): the lids'
  // and the brows', not the gaze angles.
  if (const EyeChannel* c = find_eye_channel(shape_name))
    return c->file_per_unit == 1.0 && c->lo == 0 && c->hi == 1 ? face.eyes.*(c->field) : 0.0f;
  const int k = face.shapes.empty() ? -1 : shape_index(shape_name);
  return k >= 0 ? face.shapes[static_cast<size_t>(k)] : 0.0f;
}

glm::vec3 gaze_direction(const EyeState& eyes) {
  const float cy = std::cos(eyes.gaze_yaw_radians), sy = std::sin(eyes.gaze_yaw_radians);
  const float cp = std::cos(eyes.gaze_pitch_radians), sp = std::sin(eyes.gaze_pitch_radians);
  return {sy * cp, sp, cy * cp};
}

FaceState Animation::at_time(double seconds) const {
  if (frames.empty()) {
    FaceState rest;
    rest.weights.assign(static_cast<size_t>(components), 0.0f);
    return rest;
  }
  const double x = std::clamp(seconds * fps, 0.0, static_cast<double>(frames.size() - 1));
  const size_t i = static_cast<size_t>(std::floor(x));
  const size_t j = std::min(i + 1, frames.size() - 1);
  const float t = static_cast<float>(x - static_cast<double>(i));
  FaceState s = frames[i];
  for (size_t k = 0; k < s.weights.size(); ++k) s.weights[k] += t * (frames[j].weights[k] - s.weights[k]);
  s.jaw_radians += t * (frames[j].jaw_radians - s.jaw_radians);
  for (const EyeChannel& c : kEyeChannels) s.eyes.*(c.field) += t * (frames[j].eyes.*(c.field) - s.eyes.*(c.field));
  for (size_t k = 0; k < s.shapes.size() && k < frames[j].shapes.size(); ++k) s.shapes[k] += t * (frames[j].shapes[k] - s.shapes[k]);
  return s;
}

Animation read_animation(const std::filesystem::path& path) {
  const std::string text = read_file(path, "the animation file", kMaxAnimationFileBytes);
  const std::string ext = path.extension().string();
  if (ext == ".json") return parse_json(path, text);
  if (ext == ".csv") return parse_csv(path, text);
  fail_in_file(path, "expected an animation file ending in .json or .csv");
}

void write_animation_json(const std::filesystem::path& path, const Animation& anim) {
  write_file_atomic(path, animation_to_json(anim).dump(1) + "\n");
}

nlohmann::json animation_to_json(const Animation& anim) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["fps"] = anim.fps;
  j["components"] = anim.components;
  j["frames"] = nlohmann::json::array();
  for (const FaceState& s : anim.frames) {
    nlohmann::json f = {{"weights", s.weights}};
    if (anim.has_jaw) f["jaw_degrees"] = s.jaw_radians * 180.0 / kPi;
    if (anim.has_eyes) {
      nlohmann::json ch = nlohmann::json::object();
      for (const EyeChannel& c : kEyeChannels) ch[c.name] = s.eyes.*(c.field) * c.file_per_unit;
      f["channels"] = std::move(ch);
    }
    if (anim.has_shapes) {
      nlohmann::json sh = nlohmann::json::object();
      for (size_t k = 0; k < s.shapes.size(); ++k) sh[named_shape_names()[k]] = s.shapes[k];
      f["shapes"] = std::move(sh);
    }
    j["frames"].push_back(std::move(f));
  }
  return j;
}

void write_animation_csv(const std::filesystem::path& path, const Animation& anim) {
  std::ostringstream out;
  out << "frame,time";
  for (int k = 1; k <= anim.components; ++k) out << ",w" << k;
  if (anim.has_jaw) out << ",jaw_degrees";
  if (anim.has_eyes)
    for (const EyeChannel& c : kEyeChannels) out << ',' << c.name;
  if (anim.has_shapes)
    for (const std::string& n : named_shape_names()) out << ',' << n;
  out << '\n';
  out.precision(9);
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    out << n << ',' << static_cast<double>(n) / anim.fps;
    for (float w : anim.frames[n].weights) out << ',' << w;
    if (anim.has_jaw) out << ',' << anim.frames[n].jaw_radians * 180.0 / kPi;
    if (anim.has_eyes)
      for (const EyeChannel& c : kEyeChannels) out << ',' << anim.frames[n].eyes.*(c.field) * c.file_per_unit;
    if (anim.has_shapes)
      for (size_t k = 0; k < named_shape_names().size(); ++k)
        out << ',' << (k < anim.frames[n].shapes.size() ? anim.frames[n].shapes[k] : 0.0f);
    out << '\n';
  }
  write_file_atomic(path, out.str());
}

}  // namespace speechface::scene
