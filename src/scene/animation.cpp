#include "scene/animation.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/file.h"
#include "core/error.h"

namespace speechface::scene {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kFormat = "speechface-anim";
constexpr int kVersion = 1;

Animation parse_json(const std::filesystem::path& path, const std::string& text) {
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
  if (need("format") != kFormat) fail_in_file(path, std::string("\"format\" must be \"") + kFormat + "\"");
  if (need("version").get<int>() > kVersion)
    fail_in_file(path, "written by a newer speechface (version " + need("version").dump() + ")");
  Animation a;
  a.fps = need("fps").get<double>();
  a.components = need("components").get<int>();
  if (!(a.fps > 0.0) || a.components < 0) fail_in_file(path, "fps must be positive and components >= 0");
  const nlohmann::json& frames = need("frames");
  if (!frames.is_array()) fail_in_file(path, "\"frames\" must be an array");
  a.has_jaw = !frames.empty() && frames[0].contains("jaw_degrees");
  for (size_t i = 0; i < frames.size(); ++i) {
    const nlohmann::json& f = frames[i];
    FaceState s;
    if (!f.contains("weights") || !f["weights"].is_array() || f["weights"].size() != static_cast<size_t>(a.components))
      fail_in_file(path, "frame " + std::to_string(i) + ": expected " + std::to_string(a.components) + " weights");
    for (const auto& w : f["weights"]) s.weights.push_back(w.get<float>());
    s.jaw_radians = static_cast<float>(f.value("jaw_degrees", 0.0) * kPi / 180.0);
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
  a.has_jaw = header.back() == "jaw_degrees";
  a.components = static_cast<int>(header.size()) - 2 - (a.has_jaw ? 1 : 0);
  std::vector<double> times;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      throw Error(FileLoc{path.string(), line_no, 1},
                  "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
    try {
      FaceState s;
      times.push_back(std::stod(cells[1]));
      for (int k = 0; k < a.components; ++k) s.weights.push_back(std::stof(cells[2 + static_cast<size_t>(k)]));
      if (a.has_jaw) s.jaw_radians = static_cast<float>(std::stod(cells.back()) * kPi / 180.0);
      a.frames.push_back(std::move(s));
    } catch (const std::logic_error&) {
      throw Error(FileLoc{path.string(), line_no, 1}, "expected numbers");
    }
  }
  a.fps = times.size() >= 2 && times[1] > times[0] ? 1.0 / (times[1] - times[0]) : 25.0;
  return a;
}

}  // namespace

FaceState Animation::at_time(double seconds) const {
  if (frames.empty()) return FaceState{std::vector<float>(static_cast<size_t>(components), 0.0f), 0.0f};
  const double x = std::clamp(seconds * fps, 0.0, static_cast<double>(frames.size() - 1));
  const size_t i = static_cast<size_t>(std::floor(x));
  const size_t j = std::min(i + 1, frames.size() - 1);
  const float t = static_cast<float>(x - static_cast<double>(i));
  FaceState s = frames[i];
  for (size_t k = 0; k < s.weights.size(); ++k) s.weights[k] += t * (frames[j].weights[k] - s.weights[k]);
  s.jaw_radians += t * (frames[j].jaw_radians - s.jaw_radians);
  return s;
}

Animation read_animation(const std::filesystem::path& path) {
  const std::string text = read_file(path, "the animation file");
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
    j["frames"].push_back(std::move(f));
  }
  return j;
}

void write_animation_csv(const std::filesystem::path& path, const Animation& anim) {
  std::ostringstream out;
  out << "frame,time";
  for (int k = 1; k <= anim.components; ++k) out << ",w" << k;
  out << (anim.has_jaw ? ",jaw_degrees\n" : "\n");
  out.precision(9);
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    out << n << ',' << static_cast<double>(n) / anim.fps;
    for (float w : anim.frames[n].weights) out << ',' << w;
    if (anim.has_jaw) out << ',' << anim.frames[n].jaw_radians * 180.0 / kPi;
    out << '\n';
  }
  write_file_atomic(path, out.str());
}

}  // namespace speechface::scene
