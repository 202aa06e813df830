#include "render/cryptomatte.h"

#include <murmurhash.h>

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace speechface::render {

uint32_t cryptomatte_hash(const std::string& name) {
  uint32_t hash[1] = {0};
  lmmh_x86_32(name.data(), static_cast<unsigned>(name.size()), 0, hash);
  // An exponent of all zeros (denormals, zero) or all ones (inf, NaN) would not survive
  // compositing maths: the specification flips its lowest bit.
  const uint32_t exponent = (hash[0] >> 23) & 255u;
  if (exponent == 0 || exponent == 255) hash[0] ^= 1u << 23;
  return hash[0];
}

float cryptomatte_id(const std::string& name) {
  const uint32_t bits = cryptomatte_hash(name);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

namespace {
std::string hex(uint32_t v, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "%08x", v);
  return std::string(text).substr(0, static_cast<size_t>(digits));
}
}  // namespace

std::vector<std::pair<std::string, std::string>> cryptomatte_metadata(const std::string& layer,
                                                                      const std::vector<std::string>& names) {
  uint32_t layer_hash[1] = {0};
  lmmh_x86_32(layer.data(), static_cast<unsigned>(layer.size()), 0, layer_hash);
  const std::string prefix = "cryptomatte/" + hex(layer_hash[0], 7) + "/";
  nlohmann::ordered_json manifest = nlohmann::ordered_json::object();
  for (const std::string& n : names) manifest[n] = hex(cryptomatte_hash(n), 8);
  return {{prefix + "name", layer},
          {prefix + "hash", "MurmurHash3_32"},
          {prefix + "conversion", "uint32_to_float32"},
          {prefix + "manifest", manifest.dump()}};
}

std::vector<float> cryptomatte_matte(const Image& image, const std::string& layer, float id) {
  std::vector<int> channels;
  for (int pair = 0;; ++pair) {
    const std::string base = layer + (pair < 10 ? "0" : "") + std::to_string(pair);
    const int r = image.channel_index(base + ".R");
    if (r < 0) break;
    for (const char* c : {".R", ".G", ".B", ".A"}) {
      const int k = image.channel_index(base + c);
      if (k < 0) throw Error("Cryptomatte layer " + layer + ": " + base + c + " is missing");
      channels.push_back(k);
    }
  }
  if (channels.empty()) throw Error("the image has no Cryptomatte layer " + layer);
  const size_t n = static_cast<size_t>(image.width) * image.height, nc = image.channels.size();
  std::vector<float> matte(n, 0.0f);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k + 1 < channels.size(); k += 2)
      if (image.pixels[i * nc + channels[k]] == id) matte[i] += image.pixels[i * nc + channels[k + 1]];
  return matte;
}

}  // namespace speechface::render
