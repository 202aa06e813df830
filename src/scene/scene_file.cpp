#include "scene/scene_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/file.h"
#include "core/shape_names.h"
#include "core/text_fields.h"
#include "core/toml_place.h"
#include "core/error.h"

namespace speechface::scene {

namespace {
namespace fs = std::filesystem;

FileLoc loc(const fs::path& file, const toml::source_region& r) { return toml_place(file, r); }

// Reads one table's keys, remembers which were asked for, and rejects the rest.
class Fields {
 public:
  Fields(const toml::table& table, std::string section, const fs::path& file)
      : table_(table), section_(std::move(section)), file_(file) {}

  const toml::node* node(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  double number(std::string_view key, double fallback, double lo = -1e30, double hi = 1e30) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    std::optional<double> v = n->value<double>();
    if (!v) fail(*n, key, "expected a number");
    if (!std::isfinite(*v)) fail(*n, key, "expected a finite number, got " + trim(*v));
    // Written so that NaN fails too (every comparison with NaN is false).
    if (!(*v >= lo && *v <= hi))
      fail(*n, key, "expected a value in [" + trim(lo) + ", " + trim(hi) + "], got " + trim(*v));
    return *v;
  }
  float real(std::string_view key, float fallback, double lo = -1e30, double hi = 1e30) {
    return static_cast<float>(number(key, fallback, lo, hi));
  }
  int integer(std::string_view key, int fallback, int lo, int hi) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    if (!n->is_integer()) fail(*n, key, "expected an integer");
    const int64_t v = n->as_integer()->get();
    if (v < lo || v > hi) fail(*n, key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
    return static_cast<int>(v);
  }
  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(*n, key, "expected true or false");
    return n->as_boolean()->get();
  }
  std::string string(std::string_view key, const std::string& fallback) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    if (!n->is_string()) fail(*n, key, "expected a string");
    return n->as_string()->get();
  }
  std::string choice(std::string_view key, const std::string& fallback, const std::vector<std::string>& allowed) {
    const toml::node* n = node(key);
    const std::string v = string(key, fallback);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) fail(*n, key, expected_one_of(v, allowed));
    return v;
  }
  // A file name: relative to the scene file's folder; no control characters (a newline in a
  // name would end a line of a farm script); with `extensions`, one of them (lower case).
  fs::path path(std::string_view key, const std::vector<std::string>& extensions = {}) {
    const std::string s = string(key, "");
    if (s.empty()) return {};
    if (text::has_control_character(s))
      fail(*node(key), key, "a file name may not hold control characters (newlines, tabs, escapes)");
    fs::path p(s);
    if (!extensions.empty() && std::find(extensions.begin(), extensions.end(), p.extension().string()) == extensions.end()) {
      std::string list;
      for (const std::string& e : extensions) list += (list.empty() ? "" : " or ") + e;
      fail(*node(key), key, "expected a file name ending in " + list + ", got \"" + s + "\"");
    }
    return p.is_absolute() ? p : file_.parent_path() / p;
  }
  // Each component in [lo, hi]: colours and intensities stay far from half-float's 65504 and
  // directions far from float overflow when they are normalised.
  glm::vec3 vec3(std::string_view key, glm::vec3 fallback, double lo = -1e6, double hi = 1e6) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) fail(*n, key, "expected an array of 3 numbers");
    glm::vec3 v;
    for (size_t i = 0; i < 3; ++i) {
      std::optional<double> x = (*a)[i].value<double>();
      if (!x) fail((*a)[i], key, "expected a number");
      if (!std::isfinite(*x)) fail((*a)[i], key, "expected a finite number");
      if (!(*x >= lo && *x <= hi))
        fail((*a)[i], key, "expected numbers in [" + trim(lo) + ", " + trim(hi) + "], got " + trim(*x));
      v[static_cast<int>(i)] = static_cast<float>(*x);
    }
    return v;
  }
  std::vector<float> floats(std::string_view key, double lo, double hi) {
    const toml::node* n = node(key);
    std::vector<float> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(*n, key, "expected an array of numbers");
    for (const toml::node& e : *a) {
      std::optional<double> x = e.value<double>();
      if (!x) fail(e, key, "expected a number");
      if (!std::isfinite(*x)) fail(e, key, "expected a finite number");
      if (!(*x >= lo && *x <= hi)) fail(e, key, "expected numbers in [" + trim(lo) + ", " + trim(hi) + "], got " + trim(*x));
      out.push_back(static_cast<float>(*x));
    }
    return out;
  }
  std::vector<std::string> strings(std::string_view key, const std::vector<std::string>& fallback,
                                   const std::vector<std::string>& allowed) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a) fail(*n, key, "expected an array of strings");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail(e, key, "expected a string");
      const std::string s = e.as_string()->get();
      if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
        fail(e, key, "unknown value \"" + s + "\"" + suggestion(s, allowed));
      if (std::find(out.begin(), out.end(), s) != out.end()) fail(e, key, "\"" + s + "\" is listed twice");
      out.push_back(s);
    }
    return out;
  }

  // Every key not asked for is a mistake (a typo most of the time): say so.
  void finish(const std::vector<std::string>& also_allowed = {}) const {
    std::vector<std::string> known(used_.begin(), used_.end());
    known.insert(known.end(), also_allowed.begin(), also_allowed.end());
    for (const auto& [k, v] : table_) {
      const std::string key(k.str());
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      throw Error(loc(file_, k.source()), "unknown key '" + key + "' in " + section_ + suggestion(key, known));
    }
  }

  [[noreturn]] void fail(const toml::node& n, std::string_view key, const std::string& what) const {
    throw Error(loc(file_, n.source()), section_ + " " + std::string(key) + ": " + what);
  }

 private:
  static std::string trim(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
    return did_you_mean(word, candidates);
  }

  const toml::table& table_;
  std::string section_;
  const fs::path& file_;
  std::set<std::string> used_;
};

const toml::table* sub_table(const toml::table& root, std::string_view name, const fs::path& file) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw Error(loc(file, n->source()), "[" + std::string(name) + "] must be a table");
  return n->as_table();
}

Material read_material(const toml::table& t, const std::string& section, const fs::path& file) {
  Fields f(t, section, file);
  Material m;
  m.base_colour = f.vec3("base_colour", m.base_colour, 0.0, 1.0);
  m.roughness = f.real("roughness", m.roughness, 0.0, 1.0);
  m.specular = f.real("specular", m.specular, 0.0, 1.0);
  m.subsurface = f.real("subsurface", m.subsurface, 0.0, 1.0);
  m.wrap = f.real("wrap", m.wrap, 0.0, 1.0);
  m.subsurface_tint = f.vec3("subsurface_tint", m.subsurface_tint, 0.0, 1.0);
  m.eye = f.boolean("eye", m.eye);
  m.iris_colour = f.vec3("iris_colour", m.iris_colour, 0.0, 1.0);
  m.iris_degrees = f.real("iris_degrees", m.iris_degrees, 5.0, 80.0);
  m.cavity_depth = f.real("cavity_depth", m.cavity_depth, 0.0, 1e4);
  m.lip_colour = f.vec3("lip_colour", m.lip_colour, -1.0, 1.0);
  f.finish();
  return m;
}

uint64_t fnv1a(std::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

int last_frame(const OutputSettings& output, double animation_seconds) {
  if (output.last_frame >= 0) return output.last_frame;
  if (!(animation_seconds > 0)) return output.first_frame;
  const double frames = std::ceil(animation_seconds * output.fps - 1e-9);
  if (!(frames <= kMaxFrame))
    throw Error("the animation lasts " + std::to_string(animation_seconds) + " s: more than the " +
                std::to_string(kMaxFrame) + " frames a render may have at " + std::to_string(output.fps) + " fps");
  return std::max(output.first_frame, static_cast<int>(frames) - 1);
}

FrameRange parse_frame_range(std::string_view text, std::string_view option) {
  const std::string name(option);
  auto number = [&](std::string_view digits) {
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw Error(name + ": expected A-B or N (whole frame numbers 0.." + std::to_string(kMaxFrame) + "), got \"" +
                  std::string(text) + "\"");
    if (digits.size() > 8 || std::stol(std::string(digits)) > kMaxFrame)
      throw Error(name + ": frame " + std::string(digits) + " is out of range (at most " + std::to_string(kMaxFrame) + ")");
    return static_cast<int>(std::stol(std::string(digits)));
  };
  const size_t dash = text.find('-');
  FrameRange r;
  r.first = number(text.substr(0, dash));
  r.last = dash == std::string_view::npos ? r.first : number(text.substr(dash + 1));
  if (r.last < r.first)
    throw Error(name + ": " + std::string(text) + " is empty (the first frame comes after the last)");
  return r;
}

void check_frame_pattern(const std::string& pattern) {
  frame_file_name(pattern, 0);
  if (pattern.find('/') != std::string::npos || pattern.find('\\') != std::string::npos || pattern == "." ||
      pattern.find("..") != std::string::npos)
    throw Error("output pattern \"" + pattern + "\" must be a file name inside the output folder (no /, \\ or ..)");
  if (text::has_control_character(pattern))
    throw Error("output pattern \"" + pattern + "\" holds a control character");
  if (pattern.size() < 5 || pattern.substr(pattern.size() - 4) != ".exr")
    throw Error("output pattern \"" + pattern + "\": frames are OpenEXR files, so the name must end in .exr");
  if (pattern.size() > 200) throw Error("output pattern: at most 200 characters, got " + std::to_string(pattern.size()));
}

std::string frame_file_name(const std::string& pattern, int frame) {
  const size_t open = pattern.find('{');
  const size_t close = pattern.find('}', open == std::string::npos ? 0 : open);
  if (open == std::string::npos || close == std::string::npos)
    throw Error("output pattern \"" + pattern + "\" has no {} for the frame number");
  const std::string spec = pattern.substr(open + 1, close - open - 1);
  int width = 0;
  if (!spec.empty()) {
    // Only {:0Nd} / {:Nd}: the forms frame sequences use.
    if (spec.size() < 3 || spec[0] != ':' || spec.back() != 'd')
      throw Error("output pattern \"" + pattern + "\": expected {} or {:04d}, got {" + spec + "}");
    const std::string digits = spec.substr(1, spec.size() - 2);
    if (digits.empty() || digits.size() > 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw Error("output pattern \"" + pattern + "\": expected {} or {:04d}, got {" + spec + "}");
    width = std::stoi(digits);
  }
  std::string number = std::to_string(frame);
  if (static_cast<int>(number.size()) < width) number.insert(0, static_cast<size_t>(width) - number.size(), '0');
  return pattern.substr(0, open) + number + pattern.substr(close + 1);
}

Scene parse_scene(std::string_view text, const fs::path& path) {
  toml::table root;
  try {
    root = toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    throw Error(loc(path, e.source()), std::string("not valid TOML: ") + std::string(e.description()));
  }
  Scene scene;
  scene.file = path;
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  scene.hash = hash;

  if (const toml::table* t = sub_table(root, "output", path)) {
    Fields f(*t, "[output]", path);
    OutputSettings& o = scene.output;
    o.folder = f.path("folder");
    if (o.folder.empty()) o.folder = path.parent_path() / "out";
    o.pattern = f.string("pattern", o.pattern);
    // Validated now, not at frame 0 of a long render, and named by its place.
    if (const toml::node* p = t->get("pattern")) {
      try {
        check_frame_pattern(o.pattern);
      } catch (const Error& e) {
        f.fail(*p, "pattern", e.what());
      }
    }
    scene.render.width = f.integer("width", scene.render.width, 1, 16384);
    scene.render.height = f.integer("height", scene.render.height, 1, 16384);
    if (static_cast<long>(scene.render.width) * scene.render.height > kMaxFramePixels)
      f.fail(*t->get(t->contains("height") ? "height" : "width"), "width x height",
             std::to_string(scene.render.width) + "x" + std::to_string(scene.render.height) + " is more than the " +
             std::to_string(kMaxFramePixels) + " pixels (7680x4320) a frame may have");
    o.fps = f.number("fps", o.fps, 1.0, 1000.0);
    o.first_frame = f.integer("first_frame", 0, 0, kMaxFrame);
    o.last_frame = f.integer("last_frame", -1, o.first_frame, kMaxFrame);
    o.aovs = f.strings("aovs", o.aovs, {"beauty", "Z", "N", "albedo", "id", "cryptomatte", "motion"});
    o.compression = f.choice("compression", o.compression, {"none", "zip", "zips", "piz", "rle", "pxr24", "b44", "dwaa", "dwab"});
    o.channel_names = f.choice("channel_names", o.channel_names, {"speechface", "blender"});
    o.multipart = f.choice("layout", "single", {"single", "multipart"}) == "multipart";
    // The extension is the format: a preview is an MP4 movie, a contact sheet a PNG. It also
    // keeps either from landing on a frame (.exr) of the same render.
    o.preview = f.path("preview", {".mp4"});
    o.contact_sheet = f.path("contact_sheet", {".png"});
    o.contact_sheet_every = f.integer("contact_sheet_every", o.contact_sheet_every, 1, kMaxFrame);
    o.contact_sheet_columns = f.integer("contact_sheet_columns", o.contact_sheet_columns, 1, 100);
    o.contact_sheet_tile_width = f.integer("contact_sheet_tile_width", o.contact_sheet_tile_width, 16, 4096);
    if (o.contact_sheet_columns * o.contact_sheet_tile_width > kMaxSheetSide)
      f.fail(*t->get(t->contains("contact_sheet_columns") ? "contact_sheet_columns" : "contact_sheet_tile_width"),
             "contact_sheet_columns x contact_sheet_tile_width",
             std::to_string(o.contact_sheet_columns) + " tiles of " + std::to_string(o.contact_sheet_tile_width) +
                 " pixels make a sheet wider than " + std::to_string(kMaxSheetSide));
    f.finish();
  } else {
    scene.output.folder = path.parent_path() / "out";
  }

  if (const toml::table* t = sub_table(root, "camera", path)) {
    scene.camera_given = true;
    Fields f(*t, "[camera]", path);
    Camera& c = scene.camera;
    c.position = f.vec3("position", c.position);
    c.target = f.vec3("target", c.target);
    c.up = f.vec3("up", c.up);
    const bool has_fov = t->contains("fov");
    const bool has_focal = t->contains("focal_length");
    if (has_fov && has_focal)
      f.fail(*t->get("focal_length"), "focal_length", "give fov or focal_length + sensor_height, not both");
    c.fov_y_degrees = f.real("fov", c.fov_y_degrees, 1.0, 170.0);
    if (has_focal) {
      const double focal = f.number("focal_length", 50.0, 1.0, 2000.0);
      const double sensor = f.number("sensor_height", 24.0, 1.0, 100.0);
      c.fov_y_degrees = static_cast<float>(2.0 * std::atan(sensor / (2.0 * focal)) * 180.0 / 3.14159265358979);
    } else {
      f.node("sensor_height");
    }
    c.near_clip = f.real("near", c.near_clip, 1e-4, 1e6);
    c.far_clip = f.real("far", c.far_clip, c.near_clip, 1e9);
    if (!(c.far_clip > c.near_clip * 1.0001f))
      f.fail(t->contains("far") ? *t->get("far") : static_cast<const toml::node&>(*t), "far", "must be greater than near");
    if (glm::length(c.position - c.target) < 1e-6f) f.fail(*t, "target", "the camera is at its target");
    // A zero up, or one along the view, leaves the camera's roll undefined (NaN matrices).
    const glm::dvec3 view = glm::normalize(glm::dvec3(c.target) - glm::dvec3(c.position));
    if (glm::length(glm::dvec3(c.up)) < 1e-6 ||
        glm::length(glm::cross(view, glm::normalize(glm::dvec3(c.up)))) < 1e-3)
      f.fail(t->contains("up") ? *t->get("up") : static_cast<const toml::node&>(*t), "up",
             "must not be zero or along the view direction (position -> target)");
    f.finish();
  }

  if (const toml::node* n = root.get("light")) {
    const toml::array* lights = n->as_array();
    if (!lights || !lights->is_array_of_tables()) throw Error(loc(path, n->source()), "light: expected [[light]] tables");
    if (lights->size() > 4) throw Error(loc(path, n->source()), "at most 4 [[light]] tables are supported");
    int shadowing = 0;
    for (const toml::node& e : *lights) {
      Fields f(*e.as_table(), "[[light]]", path);
      Light l;
      l.type = f.choice("type", "directional", {"directional", "point"}) == "point" ? Light::Type::point
                                                                                      : Light::Type::directional;
      if (l.type == Light::Type::directional) {
        l.direction = f.vec3("direction", l.direction);
        if (glm::length(l.direction) < 1e-6f) f.fail(e, "direction", "must not be zero");
      } else {
        l.position = f.vec3("position", l.position);
      }
      l.colour = f.vec3("colour", l.colour, 0.0, 100.0);
      // A point light's intensity is at 1 unit (mm for the shipped head): lighting a face from
      // half a metre takes 1e5 and more. A directional one lights a facing diffuser to it.
      l.intensity = f.real("intensity", l.intensity, 0.0, l.type == Light::Type::point ? 1e12 : 1e4);
      l.shadow = f.boolean("shadow", l.shadow);
      if (l.shadow && ++shadowing > kMaxShadowingLights)
        f.fail(*e.as_table()->get("shadow"), "shadow",
               "at most " + std::to_string(kMaxShadowingLights) + " lights cast shadows (a shadow map each)");
      f.finish();
      scene.lights.push_back(l);
    }
  }

  if (const toml::table* t = sub_table(root, "environment", path)) {
    Fields f(*t, "[environment]", path);
    scene.environment = f.path("map");
    scene.environment_intensity = f.real("intensity", 1.0f, 0.0, 1e3);
    scene.render.ambient = f.vec3("ambient", scene.render.ambient, 0.0, 1e3);
    f.finish();
  }

  if (const toml::table* t = sub_table(root, "head", path)) {
    Fields f(*t, "[head]", path);
    scene.head.rig = f.path("rig");
    scene.head.arkit_head = f.path("arkit_head");
    scene.head.hair = f.boolean("hair", scene.head.hair);
    if (const toml::node* m = f.node("materials")) {
      if (!m->is_table()) f.fail(*m, "materials", "expected a table of [head.materials.NAME]");
      for (const auto& [name, value] : *m->as_table()) {
        if (!value.is_table()) f.fail(value, "materials", "expected a table");
        scene.head.materials[std::string(name.str())] =
            read_material(*value.as_table(), "[head.materials." + std::string(name.str()) + "]", path);
      }
    }
    f.finish();
    if (scene.head.rig.empty()) throw Error(loc(path, t->source()), "[head] needs rig = \"FILE\"");
  } else {
    throw Error(FileLoc{path.string()}, "the scene has no [head] table (rig = \"FILE\")");
  }

  if (const toml::table* t = sub_table(root, "animation", path)) {
    Fields f(*t, "[animation]", path);
    scene.animation.file = f.path("file");
    scene.animation.audio = f.path("audio");
    scene.animation.model = f.path("model");
    if (const toml::node* m = t->get("method")) {
      scene.animation.method = f.string("method", "");
      scene.animation.method_place = loc(path, m->source());
    }
    scene.animation.text = f.string("text", "");
    if (t->contains("text") && scene.animation.text.find_first_not_of(" \t\r\n") == std::string::npos)
      f.fail(*t->get("text"), "text", "the script is empty: give what is said, or leave text out to recognise the speech");
    scene.animation.text_file = f.path("text_file");
    scene.animation.language = f.choice("language", "en", {"en", "ja"});
    if (t->contains("adapt")) scene.animation.adapt = f.choice("adapt", "", {"off", "vtln", "mllr", "on"});
    if (t->contains("recognizer")) {
      scene.animation.recognizer = f.choice("recognizer", "", {"words", "phones"});
      if (scene.animation.recognizer == "words" && scene.animation.language != "en")
        f.fail(*t->get("recognizer"), "recognizer", "words are English (PocketSphinx's en-us model): use \"phones\"");
    }
    scene.animation.eyes = f.boolean("eyes", true);
    scene.animation.brows = f.boolean("brows", true);
    scene.animation.trust_script = f.boolean("trust_script", false);
    if (t->contains("posterior_scale")) scene.animation.posterior_scale = f.number("posterior_scale", 0.0, 0.0, 10.0);
    scene.animation.seed = static_cast<std::uint64_t>(f.integer("seed", 1, 0, 2147483647));
    for (const char* key : {"eyes", "brows", "seed"})
      if (t->contains(key) && scene.animation.audio.empty())
        f.fail(*t->get(key), key,
               "blinks, gaze and brows are made with an audio-driven animation (audio = \"WAV\"); an animation file "
               "carries its own");
    if (!scene.animation.text.empty() && !scene.animation.text_file.empty())
      f.fail(*t->get("text_file"), "text_file", "give text or text_file, not both");
    if (t->contains("posterior_scale") && (!scene.animation.text.empty() || !scene.animation.text_file.empty()))
      f.fail(*t->get("posterior_scale"), "posterior_scale",
             "posterior_scale is about recognition without a script: leave it out with text or text_file");
    if (t->contains("posterior_scale") && scene.animation.audio.empty())
      f.fail(*t->get("posterior_scale"), "posterior_scale", "posterior_scale needs audio = \"WAV\" to recognise");
    if (t->contains("trust_script") && scene.animation.text.empty() && scene.animation.text_file.empty())
      f.fail(*t->get("trust_script"), "trust_script", "trust_script is about a script: give text or text_file too");
    if ((!scene.animation.text.empty() || !scene.animation.text_file.empty()) && scene.animation.audio.empty())
      f.fail(*t->get(scene.animation.text.empty() ? "text_file" : "text"), "text", "a script needs audio = \"WAV\" to align it to");
    if (!scene.animation.audio.empty() && scene.animation.model.empty())
      f.fail(*t->get("audio"), "audio", "an audio-driven scene also needs model = \"MODEL\"");
    if (!scene.animation.audio.empty() && !scene.animation.file.empty())
      f.fail(*t->get("file"), "file", "give file (an animation) or audio + model (speech), not both");
    scene.animation.constant.weights = f.floats("weights", -kMaxFaceWeight, kMaxFaceWeight);
    scene.animation.constant.jaw_radians =
        static_cast<float>(f.number("jaw_degrees", 0.0, -30.0, 60.0) * 3.14159265358979 / 180.0);
    // A still of a character rig: its ARKit / Oculus shapes by name, each 0..1.
    if (const toml::node* n = f.node("shapes")) {
      if (!n->is_table()) f.fail(*n, "shapes", "expected a table of ARKit / Oculus name = weight, e.g. { jawOpen = 0.5 }");
      std::vector<float>& shapes = scene.animation.constant.shapes;
      shapes.assign(named_shape_names().size(), 0.0f);
      for (const auto& [name, value] : *n->as_table()) {
        const std::optional<std::string> canonical = canonical_shape_name(name.str());
        if (!canonical) f.fail(value, "shapes", "unknown shape: " + expected_one_of(std::string(name.str()), named_shape_names()));
        const std::optional<double> v = value.value<double>();
        if (!v || !(*v >= 0.0 && *v <= 1.0)) f.fail(value, "shapes", std::string(name.str()) + ": expected a weight in [0, 1]");
        shapes[static_cast<size_t>(named_shape_index(*canonical))] = static_cast<float>(*v);
      }
    }
    f.finish();
  }

  if (const toml::table* t = sub_table(root, "render", path)) {
    Fields f(*t, "[render]", path);
    RenderSettings& r = scene.render;
    r.subdivision_level = f.integer("subdivision", r.subdivision_level, 0, 4);
    r.samples = f.integer("samples", r.samples, 1, 8);
    if (r.samples != 1 && r.samples != 4 && r.samples != 8) f.fail(*t->get("samples"), "samples", "expected 1, 4 or 8");
    r.background = f.vec3("background", r.background, 0.0, 1e4);
    r.transparent = f.boolean("transparent", r.transparent);
    r.shadow_map_size = f.integer("shadow_map_size", r.shadow_map_size, 64, 8192);
    r.shadow_penumbra = static_cast<float>(f.number("shadow_penumbra", r.shadow_penumbra, 0.0, 1000.0));
    r.motion_blur = static_cast<float>(f.number("motion_blur", r.motion_blur, 0.0, 1.0));
    r.motion_blur_samples = f.integer("motion_blur_samples", r.motion_blur_samples, 2, 64);
    f.finish();
  }

  Fields top(root, "the scene", path);
  top.finish({"output", "camera", "light", "environment", "head", "animation", "render"});
  return scene;
}

Scene load_scene(const fs::path& path) {
  return parse_scene(read_file(path, "the scene file", kMaxSceneFileBytes), path);
}

}  // namespace speechface::scene
