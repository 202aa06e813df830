// What the look issue (15) measures on rendered frames: per object (the id AOV, named by
// the frames' speechface:objects metadata), the luminance of its beauty pixels over all
// frames (median, 99th percentile) and on how many frames it shows; with the animation's
// debug track, on how many open-vowel frames the upper teeth show.
//   look_stats FRAMES_DIR [ANIMATION_JSON]
// Prints one JSON object. Luminance: Rec. 709 Y of the linear beauty.
//   look_stats --head-box FRAMES_DIR [EVERY]
// Prints W:H:X:Y (ffmpeg's crop), the box around every head pixel of every EVERY-th frame
// (default 1) plus a 4 % margin, clamped to the frame: make demo's contact sheet at the
// face's scale.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// Reads one frame's channels as floats; false (and a message) when it cannot.
bool read_frame(const fs::path& file, OIIO::ImageSpec& spec, std::vector<float>& pixels) {
  auto input = OIIO::ImageInput::open(file.string());
  if (!input) {
    std::fprintf(stderr, "%s: %s\n", file.c_str(), OIIO::geterror().c_str());
    return false;
  }
  spec = input->spec();
  pixels.resize(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) * static_cast<size_t>(spec.nchannels));
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    std::fprintf(stderr, "%s: %s\n", file.c_str(), input->geterror().c_str());
    return false;
  }
  return true;
}

std::vector<fs::path> exr_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".exr") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

int head_box(const fs::path& dir, size_t every) {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1, width = 0, height = 0;
  const std::vector<fs::path> files = exr_files(dir);
  for (size_t n = 0; n < files.size(); n += every) {
    auto input = OIIO::ImageInput::open(files[n].string());
    const int id = input ? input->spec().channelindex("id") : -1;
    if (id < 0) {
      std::fprintf(stderr, "%s: cannot read its id AOV\n", files[n].c_str());
      return 1;
    }
    width = input->spec().width, height = input->spec().height;
    std::vector<float> ids(static_cast<size_t>(width) * static_cast<size_t>(height));
    if (!input->read_image(0, 0, id, id + 1, OIIO::TypeDesc::FLOAT, ids.data())) {
      std::fprintf(stderr, "%s: %s\n", files[n].c_str(), input->geterror().c_str());
      return 1;
    }
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (ids[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)] > 0.0f)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (x1 < 0) {
    std::fprintf(stderr, "%s: no head pixel in any frame\n", dir.c_str());
    return 1;
  }
  const int margin = std::max(2, (x1 - x0 + y1 - y0) / 50);
  x0 = std::max(0, x0 - margin) & ~1, y0 = std::max(0, y0 - margin) & ~1;
  x1 = std::min(width - 1, x1 + margin), y1 = std::min(height - 1, y1 + margin);
  std::printf("%d:%d:%d:%d\n", (x1 - x0 + 1) & ~1, (y1 - y0 + 1) & ~1, x0, y0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "--head-box")
    return head_box(argv[2], argc > 3 ? static_cast<size_t>(std::max(1, std::atoi(argv[3]))) : 1);
  if (argc < 2) {
    std::fprintf(stderr, "usage: look_stats FRAMES_DIR [ANIMATION_JSON]\n");
    return 2;
  }
  const std::vector<fs::path> files = exr_files(argv[1]);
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
    OIIO::ImageSpec spec;
    std::vector<float> pixels_rgba;
    if (!read_frame(files[n], spec, pixels_rgba)) return 1;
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
