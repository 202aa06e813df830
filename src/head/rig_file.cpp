#include "head/rig_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_header.h"
#include "core/file.h"
#include "core/shape_names.h"

namespace speechface::head {

namespace {
constexpr const char* kFormat = "speechface-rig";
constexpr int kVersion = 1;
using nlohmann::json;

json vec3(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3f to_vec3(const json& j, const std::filesystem::path& path, const std::string& what) {
  if (!j.is_array() || j.size() != 3) fail_in_file(path, what + ": expected [x, y, z]");
  for (const json& x : j)
    if (!x.is_number() || !(std::abs(x.get<double>()) <= 1e6))
      fail_in_file(path, what + ": expected finite numbers within +-1e6 (the rig's units)");
  return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

// A JSON integer, not 3.5 silently read as 3 (issue 19).
int integer(const json& j, const std::filesystem::path& path, const std::string& what) {
  if (!j.is_number_integer()) fail_in_file(path, what + ": expected an integer, got " + j.dump());
  const auto v = j.get<long long>();
  if (v < -2147483647LL || v > 2147483647LL) fail_in_file(path, what + ": " + j.dump() + " is out of range");
  return static_cast<int>(v);
}

std::vector<int> integers(const json& j, const std::filesystem::path& path, const std::string& what) {
  if (!j.is_array()) fail_in_file(path, what + ": expected an array of integers");
  std::vector<int> out;
  out.reserve(j.size());
  for (const json& x : j) out.push_back(integer(x, path, what));
  return out;
}

std::vector<float> finite_floats(const json& j, const std::filesystem::path& path, const std::string& what) {
  if (!j.is_array()) fail_in_file(path, what + ": expected an array of numbers");
  std::vector<float> out;
  out.reserve(j.size());
  for (const json& x : j) {
    if (!x.is_number() || !(std::abs(x.get<double>()) <= 3e38)) fail_in_file(path, what + ": expected finite numbers");
    out.push_back(x.get<float>());
  }
  return out;
}
// Names unique and non-empty, indices inside the cage, one delta per vertex.
void check_shapes(const std::vector<Shape>& shapes, int vertex_count, const std::function<void(const std::string&)>& fail) {
  std::set<std::string> names;
  for (const Shape& s : shapes) {
    if (s.name.empty()) fail("a shape has no name");
    if (!names.insert(s.name).second) fail("shape \"" + s.name + "\" is listed twice");
    if (s.vertices.size() != s.deltas.size()) fail("shape \"" + s.name + "\": vertices and deltas differ in count");
    for (int v : s.vertices)
      if (v < 0 || v >= vertex_count) fail("shape \"" + s.name + "\" moves vertex " + std::to_string(v) + ", not in the mesh");
  }
}

json shape_json(const Shape& s) {
  json d = json::array();
  for (const Eigen::Vector3f& v : s.deltas) d.push_back(vec3(v));
  return {{"name", s.name}, {"vertices", s.vertices}, {"deltas", d}};
}

Shape shape_from_json(const json& j, const std::filesystem::path& path) {
  Shape s;
  if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) fail_in_file(path, "a shape needs a \"name\"");
  s.name = j["name"].get<std::string>();
  s.vertices = integers(j.at("vertices"), path, "shape \"" + s.name + "\" vertices");
  for (const json& d : j.at("deltas")) s.deltas.push_back(to_vec3(d, path, "shape \"" + s.name + "\" delta"));
  return s;
}
}  // namespace

void Rig::validate(const std::string& what) const {
  head::validate(cage, what);
  auto fail = [&](const std::string& m) { throw Error(what + ": " + m); };
  if (static_cast<int>(weight_min.size()) != components || static_cast<int>(weight_max.size()) != components)
    fail("weight_min / weight_max must have one value per component");
  for (int q = 0; q < components; ++q)
    if (!(weight_min[q] < 0.0f && weight_max[q] > 0.0f)) fail("component " + std::to_string(q + 1) + ": expects min < 0 < max");
  for (const Target& t : targets) {
    if (t.component < 0 || t.component >= components) fail("a target names component " + std::to_string(t.component + 1));
    if (t.vertices.size() != t.deltas.size()) fail("a target's vertices and deltas differ in count");
    for (int v : t.vertices)
      if (v < 0 || v >= cage.vertex_count()) fail("a target moves vertex " + std::to_string(v) + ", not in the cage");
  }
  if (jaw.vertices.size() != jaw.weights.size()) fail("jaw vertices and weights differ in count");
  for (int v : jaw.vertices)
    if (v < 0 || v >= cage.vertex_count()) fail("the jaw moves vertex " + std::to_string(v) + ", not in the cage");
  if (!jaw.degrees_per_weight.empty() && static_cast<int>(jaw.degrees_per_weight.size()) != components)
    fail("jaw degrees_per_weight must have one value per component");
  for (const RigPart& p : parts) {
    if (cage.group_index(p.group) < 0) fail("part '" + p.group + "' is not a group of the cage");
    if (p.max_level < 0 || p.max_level > 4) fail("part '" + p.group + "': max_level must be in [0, 4]");
  }
  check_shapes(shapes, cage.vertex_count(), fail);
  if (lips.vertices.size() != lips.weights.size()) fail("lips: vertices and weights differ in count");
  for (size_t k = 0; k < lips.vertices.size(); ++k) {
    if (lips.vertices[k] < 0 || lips.vertices[k] >= cage.vertex_count())
      fail("lips name vertex " + std::to_string(lips.vertices[k]) + ", not in the cage");
    if (!(lips.weights[k] >= 0.0f && lips.weights[k] <= 1.0f)) fail("lips: a weight outside 0..1");
  }
  for (const auto& [group, file] : textures) {
    if (cage.group_index(group) < 0) fail("texture of '" + group + "': not a group of the cage");
    const std::filesystem::path name = file;
    if (name.empty() || name.is_absolute() || name.has_parent_path() || name == "." || name == "..")
      fail("texture of '" + group + "' must name a file in the rig's folder, got \"" + file + "\"");
  }
  if (units != "mm" && units != "cm" && units != "dm" && units != "m")
    fail("units \"" + units + "\" (expected mm, cm, dm or m)");
}

Rig read_rig(const std::filesystem::path& rig_json) {
  json j;
  try {
    j = json::parse(read_file(rig_json, "the rig file"));
  } catch (const json::exception& e) {
    fail_in_file(rig_json, std::string("not valid JSON: ") + e.what());
  }
  try {
    check_json_header(rig_json, j, kFormat, kVersion);
    Rig rig;
    // A rig folder is self-contained: its cage is a file beside rig.json, never a path that
    // leaves the folder (a shared rig must not make the reader open other files).
    const std::filesystem::path cage = j.at("cage").get<std::string>();
    if (cage.empty() || cage.is_absolute() || cage.has_parent_path() || cage == "." || cage == "..")
      fail_in_file(rig_json, "\"cage\" must name a file in the rig's folder, got \"" + cage.string() + "\"");
    rig.cage = read_obj(rig_json.parent_path() / cage);
    rig.units = j.value("units", "mm");
    for (const json& p : j.value("parts", json::array()))
      rig.parts.push_back({p.at("group"), p.contains("max_level") ? integer(p["max_level"], rig_json, "part max_level") : 4});
    rig.components = j.contains("components") ? integer(j["components"], rig_json, "components") : 0;
    rig.weight_min = finite_floats(j.value("weight_min", json::array()), rig_json, "weight_min");
    rig.weight_max = finite_floats(j.value("weight_max", json::array()), rig_json, "weight_max");
    for (const json& t : j.value("targets", json::array())) {
      Target target;
      target.component = integer(t.at("component"), rig_json, "target component") - 1;  // 1-based, like PCA_1
      const std::string sign = t.at("sign");
      if (sign != "+" && sign != "-") fail_in_file(rig_json, "a target's sign must be \"+\" or \"-\"");
      target.positive = sign == "+";
      target.vertices = integers(t.at("vertices"), rig_json, "target vertices");
      for (const json& d : t.at("deltas")) target.deltas.push_back(to_vec3(d, rig_json, "target delta"));
      rig.targets.push_back(std::move(target));
    }
    if (j.contains("jaw")) {
      const json& jaw = j["jaw"];
      rig.jaw.pivot = to_vec3(jaw.at("pivot"), rig_json, "jaw pivot");
      const Eigen::Vector3f axis = to_vec3(jaw.at("axis"), rig_json, "jaw axis");
      if (!(axis.norm() > 1e-6f)) fail_in_file(rig_json, "jaw axis: must not be zero (the jaw turns about it)");
      rig.jaw.axis = axis.normalized();
      rig.jaw.vertices = integers(jaw.value("vertices", json::array()), rig_json, "jaw vertices");
      rig.jaw.weights = finite_floats(jaw.value("weights", json::array()), rig_json, "jaw weights");
      rig.jaw.degrees_per_weight = finite_floats(jaw.value("degrees_per_weight", json::array()), rig_json, "jaw degrees_per_weight");
    }
    for (const json& sh : j.value("shapes", json::array())) rig.shapes.push_back(shape_from_json(sh, rig_json));
    if (j.contains("lips")) {
      rig.lips.vertices = integers(j["lips"].at("vertices"), rig_json, "lips vertices");
      rig.lips.weights = finite_floats(j["lips"].at("weights"), rig_json, "lips weights");
    }
    if (j.contains("textures"))
      for (const auto& [group, file] : j["textures"].items()) rig.textures[group] = file.get<std::string>();
    rig.validate(rig_json.string());
    return rig;
  } catch (const json::exception& e) {
    fail_in_file(rig_json, std::string("malformed rig: ") + e.what());
  }
}

void write_rig(const std::filesystem::path& dir, const Rig& rig) {
  rig.validate((dir / "rig.json").string());
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["cage"] = "cage.obj";
  j["units"] = rig.units;
  j["parts"] = json::array();
  for (const RigPart& p : rig.parts) j["parts"].push_back({{"group", p.group}, {"max_level", p.max_level}});
  j["components"] = rig.components;
  j["weight_min"] = rig.weight_min;
  j["weight_max"] = rig.weight_max;
  j["targets"] = json::array();
  for (const Target& t : rig.targets) {
    json d = json::array();
    for (const Eigen::Vector3f& v : t.deltas) d.push_back(vec3(v));
    j["targets"].push_back({{"component", t.component + 1}, {"sign", t.positive ? "+" : "-"},
                            {"vertices", t.vertices}, {"deltas", d}});
  }
  j["jaw"] = {{"pivot", vec3(rig.jaw.pivot)}, {"axis", vec3(rig.jaw.axis)}, {"vertices", rig.jaw.vertices},
              {"weights", rig.jaw.weights}, {"degrees_per_weight", rig.jaw.degrees_per_weight}};
  if (!rig.lips.vertices.empty()) j["lips"] = {{"vertices", rig.lips.vertices}, {"weights", rig.lips.weights}};
  if (!rig.shapes.empty()) {
    j["shapes"] = json::array();
    for (const Shape& sh : rig.shapes) j["shapes"].push_back(shape_json(sh));
  }
  if (!rig.textures.empty()) j["textures"] = rig.textures;
  write_obj(dir / "cage.obj", rig.cage);
  write_file_atomic(dir / "rig.json", j.dump(1) + "\n");
}

namespace {
constexpr const char* kShapesFormat = "speechface-shapes";
}  // namespace

std::vector<Shape> read_shapes(const std::filesystem::path& path, int vertex_count) {
  json j;
  try {
    j = json::parse(read_file(path, "the shapes file"));
  } catch (const json::exception& e) {
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  try {
    check_json_header(path, j, kShapesFormat, 1);
    std::vector<Shape> shapes;
    for (const json& sh : j.at("shapes")) shapes.push_back(shape_from_json(sh, path));
    check_shapes(shapes, vertex_count, [&](const std::string& m) { fail_in_file(path, m); });
    return shapes;
  } catch (const json::exception& e) {
    fail_in_file(path, std::string("malformed shapes file: ") + e.what());
  }
}

void write_shapes(const std::filesystem::path& path, const std::vector<Shape>& shapes) {
  // One line per shape, each delta in its shortest form that reads back as the same float:
  // the ARKit set (arkit.json) has 80,000 deltas, and a float widened to double prints as
  // "0.10000000149011612", tripling the file with digits the float does not hold.
  auto rounded = [](float x) {
    const double short_form = std::round(static_cast<double>(x) * 1e4) / 1e4;
    return static_cast<float>(short_form) == x ? short_form : static_cast<double>(x);
  };
  std::string text = std::string("{\"format\": \"") + kShapesFormat + "\", \"version\": 1, \"shapes\": [\n";
  for (size_t i = 0; i < shapes.size(); ++i) {
    const Shape& s = shapes[i];
    json d = json::array();
    for (const Eigen::Vector3f& v : s.deltas) d.push_back(json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())}));
    const json line = {{"name", s.name}, {"vertices", s.vertices}, {"deltas", d}};
    text += line.dump() + (i + 1 < shapes.size() ? ",\n" : "\n");
  }
  write_file_atomic(path, text + "]}\n");
}

std::pair<int, int> lip_middles(const Shape& mouth_close) {
  int upper = -1, lower = -1;
  float down = 0.0f, up = 0.0f;
  for (size_t k = 0; k < mouth_close.deltas.size(); ++k) {
    const float dy = mouth_close.deltas[k].y();
    if (dy < down) down = dy, upper = mouth_close.vertices[k];
    if (dy > up) up = dy, lower = mouth_close.vertices[k];
  }
  return {upper, lower};
}

std::pair<int, int> lip_middles(const std::vector<Shape>& shapes) {
  for (const Shape& s : shapes)
    if (canonical_shape_name(s.name).value_or("") == "mouthClose") return lip_middles(s);
  return {-1, -1};
}

}  // namespace speechface::head
