#include "testing.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>

namespace speechface::testing {
namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = fs::temp_directory_path() /
                         ("speechface-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (fs::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

fs::path shared_data_dir() {
  const char* env = std::getenv("SPEECHFACE_SHARED");
  fs::path dir = env ? fs::path(env) / "data" : fs::path("../shared/data");
  return fs::is_directory(dir) ? fs::canonical(dir) : fs::path{};
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return sab / std::sqrt(saa * sbb);
}

std::string error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

namespace {
// Bytes as base64 (a glTF data URI).
std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<uint32_t>(static_cast<uint8_t>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<uint8_t>(bytes[i + 2]);
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& buffer, const std::vector<T>& values) {
  buffer.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}
}  // namespace

// The vertices: rows bottom to top; the bottom row is skinned to teeth_lower, the next to
// Jaw, the rest to root. The target moves the two lower rows down by 5 mm.
fs::path write_skinned_jaw_gltf(const fs::path& folder, const std::string& target) {
  std::vector<float> positions, weights, displacements;
  std::vector<uint8_t> joints;
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) {
      const float y = 0.02f * static_cast<float>(row - 2);
      positions.insert(positions.end(), {0.02f * static_cast<float>(col - 2), y, 0.0f});
      const uint8_t joint = row == 0 ? 2 : (y < 0.0f ? 1 : 0);  // teeth_lower, Jaw, root
      joints.insert(joints.end(), {joint, 0, 0, 0});
      weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
      displacements.insert(displacements.end(), {0.0f, row < 2 ? -0.005f : 0.0f, 0.0f});
    }
  std::vector<uint16_t> indices;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      const uint16_t a = static_cast<uint16_t>(row * 5 + col), b = static_cast<uint16_t>(a + 1),
                     c = static_cast<uint16_t>(a + 6), d = static_cast<uint16_t>(a + 5);
      indices.insert(indices.end(), {a, b, c, a, c, d});
    }
  // Inverse bind matrices (column-major): root at the origin, Jaw at (0, 0.01, -0.02),
  // teeth_lower at (0, -0.03, 0.01).
  auto inverse_translation = [](float x, float y, float z) {
    return std::vector<float>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -x, -y, -z, 1};
  };
  std::vector<float> ibm = inverse_translation(0, 0, 0);
  for (float v : inverse_translation(0.0f, 0.01f, -0.02f)) ibm.push_back(v);
  for (float v : inverse_translation(0.0f, -0.03f, 0.01f)) ibm.push_back(v);
  std::string buffer;
  std::vector<std::pair<size_t, size_t>> views;  // offset, length
  auto add = [&](const auto& values) {
    views.emplace_back(buffer.size(), values.size() * sizeof(values[0]));
    append(buffer, values);
    while (buffer.size() % 4) buffer.push_back('\0');
  };
  add(positions), add(joints), add(weights), add(indices), add(ibm), add(displacements);
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["buffers"] = {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
  for (const auto& [offset, length] : views)
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
  j["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 25}, {"type", "VEC3"}, {"min", {-0.04, -0.04, 0}}, {"max", {0.04, 0.04, 0}}},
      {{"bufferView", 1}, {"componentType", 5121}, {"count", 25}, {"type", "VEC4"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", 25}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}},
      {{"bufferView", 4}, {"componentType", 5126}, {"count", 3}, {"type", "MAT4"}},
      {{"bufferView", 5}, {"componentType", 5126}, {"count", 25}, {"type", "VEC3"}, {"min", {0, -0.005, 0}}, {"max", {0, 0, 0}}},
  };
  j["meshes"] = {{{"name", "face"},
                  {"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
                                   {"indices", 3},
                                   {"targets", {{{"POSITION", 5}}}}}}},
                  {"extras", {{"targetNames", {target}}}}}};
  j["nodes"] = {{{"name", "face"}, {"mesh", 0}, {"skin", 0}},
                {{"name", "root"}, {"children", {2}}},
                {{"name", "Jaw"}, {"translation", {0.0, 0.01, -0.02}}, {"children", {3}}},
                {{"name", "teeth_lower"}, {"translation", {0.0, -0.04, 0.03}}}};
  j["skins"] = {{{"joints", {1, 2, 3}}, {"inverseBindMatrices", 4}}};
  j["scenes"] = {{{"nodes", {0, 1}}}};
  j["scene"] = 0;
  const fs::path path = folder / ("jaw_" + target + ".gltf");
  std::ofstream(path) << j.dump();
  return path;
}

}  // namespace speechface::testing

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer's suppressions for every test program (LSan calls this hook): leaks inside
// Debian's libraries, not ours, each with the test that shows it.
// - assimp 5.2.5's FBX reader leaks its parser's tokens when a file is cut mid-way and it
//   throws from inside: CharacterFile.ABrokenFileIsAnErrorNamingIt.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }
#endif
