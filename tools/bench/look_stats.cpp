// What the look issue (15) measures on rendered frames: per object (the id AOV, named by
// the frames' speechface:objects metadata), the luminance of its beauty pixels over all
// frames (median, 99th percentile) and on how many frames it shows; with the animation's
// debug track, on how many open-vowel frames the upper teeth show.
//   look_stats FRAMES_DIR [ANIMATION_JSON]
// Prints one JSON object. Luminance: Rec. 709 Y of the linear beauty.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

double quantile(std::vector<float>& v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Frames whose time falls on an open vowel of the debug track (100 Hz, first_frame_time).
std::set<int> open_vowel_frames(const fs::path& animation) {
  std::ifstream in(animation);
  const nlohmann::json j = nlohmann::json::parse(in);
  const double fps = j.at("fps").get<double>();
  const nlohmann::json& debug = j.at("debug");
  const double rate = debug.at("rate").get<double>(), first = debug.at("first_frame_time").get<double>();
  const std::vector<std::string> phones = debug.at("phone").get<std::vector<std::string>>();
  static const std::set<std::string> open = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "OW", "OY"};
  std::set<int> frames;
  for (size_t n = 0; n < j.at("frames").size(); ++n) {
    const long t = std::lround((static_cast<double>(n) / fps - first) * rate);
    if (t < 0 || t >= static_cast<long>(phones.size())) continue;
    std::string p = phones[static_cast<size_t>(t)];
    while (!p.empty() && std::isdigit(static_cast<unsigned char>(p.back()))) p.pop_back();
    if (open.count(p)) frames.insert(static_cast<int>(n));
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: look_stats FRAMES_DIR [ANIMATION_JSON]\n");
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(argv[1]))
    if (e.path().extension() == ".exr") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "%s: no EXR frames\n", argv[1]);
    return 1;
  }
  const std::set<int> vowels = argc > 2 ? open_vowel_frames(argv[2]) : std::set<int>{};
  std::vector<std::string> names;
  std::map<std::string, std::vector<float>> luminance;
  std::map<std::string, int> frames_shown;
  int vowel_frames = 0, vowel_frames_upper_teeth = 0;
  for (size_t n = 0; n < files.size(); ++n) {
    auto input = OIIO::ImageInput::open(files[n].string());
    if (!input) {
      std::fprintf(stderr, "%s: %s\n", files[n].c_str(), OIIO::geterror().c_str());
      return 1;
    }
    const OIIO::ImageSpec spec = input->spec();
    std::vector<float> pixels_rgba(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) *
                                   static_cast<size_t>(spec.nchannels));
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels_rgba.data())) {
      std::fprintf(stderr, "%s: %s\n", files[n].c_str(), input->geterror().c_str());
      return 1;
    }
    if (names.empty()) {
      std::stringstream list(spec.get_string_attribute("speechface:objects"));
      for (std::string name; std::getline(list, name, ',');) names.push_back(name);
    }
    const int id = spec.channelindex("id"), r = spec.channelindex("R"), g = spec.channelindex("G"),
              b = spec.channelindex("B");
    if (id < 0 || r < 0 || names.empty()) {
      std::fprintf(stderr, "%s: needs R G B, the id AOV and speechface:objects\n", files[n].c_str());
      return 1;
    }
    std::map<std::string, int> pixels;
    const size_t stride = static_cast<size_t>(spec.nchannels);
    for (size_t i = 0; i < pixels_rgba.size(); i += stride) {
      const float* px = &pixels_rgba[i];
      const int object = static_cast<int>(std::lround(px[id]));
      if (object <= 0 || object > static_cast<int>(names.size())) continue;
      const std::string& name = names[static_cast<size_t>(object - 1)];
      luminance[name].push_back(0.2126f * px[r] + 0.7152f * px[g] + 0.0722f * px[b]);
      ++pixels[name];
    }
    for (const auto& [name, count] : pixels) frames_shown[name] += count > 0;
    if (vowels.count(static_cast<int>(n))) {
      ++vowel_frames;
      vowel_frames_upper_teeth += pixels["teeth_upper"] > 0;
    }
  }
  nlohmann::json out;
  out["frames"] = files.size();
  for (auto& [name, values] : luminance) {
    const double median = quantile(values, 0.5), p99 = quantile(values, 0.99);
    out["objects"][name] = {{"pixels", values.size()}, {"frames_shown", frames_shown[name]},
                            {"median", median}, {"p99", p99}, {"p99_over_median", median > 0 ? p99 / median : 0.0}};
  }
  // Both rows together: what the issue's "the teeth's median" is measured on.
  std::vector<float> both_rows;
  for (const char* t : {"teeth_upper", "teeth_lower"})
    if (luminance.count(t)) both_rows.insert(both_rows.end(), luminance[t].begin(), luminance[t].end());
  if (!both_rows.empty()) {
    const double median = quantile(both_rows, 0.5), p99 = quantile(both_rows, 0.99);
    out["teeth"] = {{"pixels", both_rows.size()}, {"median", median}, {"p99", p99}, {"p99_over_median", p99 / median}};
    if (luminance.count("skin")) out["teeth"]["median_over_skin"] = median / quantile(luminance["skin"], 0.5);
  }
  if (out["objects"].contains("skin")) {
    const double skin = out["objects"]["skin"]["median"].get<double>();
    for (const char* teeth : {"teeth_upper", "teeth_lower"})
      if (out["objects"].contains(teeth))
        out["objects"][teeth]["median_over_skin"] = out["objects"][teeth]["median"].get<double>() / skin;
  }
  if (argc > 2) out["open_vowel_frames"] = {{"count", vowel_frames}, {"upper_teeth_show", vowel_frames_upper_teeth}};
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}
