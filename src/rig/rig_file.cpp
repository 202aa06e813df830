#include "rig/rig_file.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace speechface::rig {

namespace {
constexpr const char* kFormat = "speechface-rig";
constexpr int kVersion = 1;
using nlohmann::json;

json vec3(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3f to_vec3(const json& j, const std::filesystem::path& path, const std::string& what) {
  if (!j.is_array() || j.size() != 3) fail_in_file(path, what + ": expected [x, y, z]");
  return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}
}  // namespace

void Rig::validate(const std::string& what) const {
  rig::validate(cage, what);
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
  for (const RigPart& p : parts)
    if (cage.group_index(p.group) < 0) fail("part '" + p.group + "' is not a group of the cage");
}

Rig read_rig(const std::filesystem::path& rig_json) {
  std::ifstream in(rig_json);
  if (!in) fail_in_file(rig_json, "cannot open the rig file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    fail_in_file(rig_json, std::string("not valid JSON: ") + e.what());
  }
  try {
    if (j.value("format", "") != kFormat) fail_in_file(rig_json, std::string("\"format\" must be \"") + kFormat + "\"");
    if (j.value("version", 0) > kVersion) fail_in_file(rig_json, "written by a newer speechface");
    Rig rig;
    rig.cage = read_obj(rig_json.parent_path() / j.at("cage").get<std::string>());
    rig.units = j.value("units", "mm");
    for (const json& p : j.value("parts", json::array())) rig.parts.push_back({p.at("group"), p.value("max_level", 4)});
    rig.components = j.value("components", 0);
    rig.weight_min = j.value("weight_min", std::vector<float>{});
    rig.weight_max = j.value("weight_max", std::vector<float>{});
    for (const json& t : j.value("targets", json::array())) {
      Target target;
      target.component = t.at("component").get<int>() - 1;  // 1-based on disk, like PCA_1 in the paper
      const std::string sign = t.at("sign");
      if (sign != "+" && sign != "-") fail_in_file(rig_json, "a target's sign must be \"+\" or \"-\"");
      target.positive = sign == "+";
      target.vertices = t.at("vertices").get<std::vector<int>>();
      for (const json& d : t.at("deltas")) target.deltas.push_back(to_vec3(d, rig_json, "target delta"));
      rig.targets.push_back(std::move(target));
    }
    if (j.contains("jaw")) {
      const json& jaw = j["jaw"];
      rig.jaw.pivot = to_vec3(jaw.at("pivot"), rig_json, "jaw pivot");
      rig.jaw.axis = to_vec3(jaw.at("axis"), rig_json, "jaw axis").normalized();
      rig.jaw.vertices = jaw.value("vertices", std::vector<int>{});
      rig.jaw.weights = jaw.value("weights", std::vector<float>{});
      rig.jaw.degrees_per_weight = jaw.value("degrees_per_weight", std::vector<float>{});
    }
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
  write_obj(dir / "cage.obj", rig.cage);
  write_file_atomic(dir / "rig.json", j.dump(1) + "\n");
}

}  // namespace speechface::rig
