#include "render/textures.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace speechface::render {

namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float c) { return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

// An 8-bit sRGB texture as linear float RGBA (alpha stays linear).
OIIO::ImageBuf to_linear(const head::ObjectTexture& t) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(t.width, t.height, 4, OIIO::TypeDesc::FLOAT));
  std::vector<float> px(t.rgba.size());
  for (size_t i = 0; i < t.rgba.size(); ++i) {
    const float v = static_cast<float>(t.rgba[i]) / 255.0f;
    px[i] = i % 4 == 3 ? v : srgb_to_linear(v);
  }
  buf.set_pixels(OIIO::ROI(0, t.width, 0, t.height, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT, px.data());
  return buf;
}

std::vector<uint8_t> to_srgb8(const OIIO::ImageBuf& buf) {
  const OIIO::ImageSpec& s = buf.spec();
  std::vector<float> px(static_cast<size_t>(s.width) * static_cast<size_t>(s.height) * 4);
  buf.get_pixels(OIIO::ROI(0, s.width, 0, s.height, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT, px.data());
  std::vector<uint8_t> out(px.size());
  for (size_t i = 0; i < px.size(); ++i) {
    const float v = std::clamp(i % 4 == 3 ? px[i] : linear_to_srgb(std::max(px[i], 0.0f)), 0.0f, 1.0f);
    out[i] = static_cast<uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

OIIO::ImageBuf resized(const OIIO::ImageBuf& src, int w, int h) {
  if (src.spec().width == w && src.spec().height == h) return src;
  OIIO::ImageBuf out = OIIO::ImageBufAlgo::resize(src, "", 0.0f, OIIO::ROI(0, w, 0, h, 0, 1, 0, 4), 1);
  if (out.has_error()) throw Error("texture resize: " + out.geterror());
  return out;
}

}  // namespace

TextureArrayTexels texture_array_texels(const std::vector<head::ObjectTexture>& textures, size_t objects) {
  TextureArrayTexels out;
  out.object_layer.assign(objects, 0u);
  int w = 0, h = 0;
  for (const head::ObjectTexture& t : textures)
    if (!t.empty()) w = std::max(w, t.width), h = std::max(h, t.height);
  if (w == 0) {  // nothing textured: one white texel
    out.levels = {{std::vector<uint8_t>{255, 255, 255, 255}}};
    return out;
  }
  w = std::min(w, kMaxTextureSide), h = std::min(h, kMaxTextureSide);
  out.width = static_cast<uint32_t>(w), out.height = static_cast<uint32_t>(h);
  out.mip_levels = 1 + static_cast<uint32_t>(std::floor(std::log2(static_cast<double>(std::max(w, h)))));
  for (size_t o = 0; o < textures.size() && o < objects; ++o) {
    const head::ObjectTexture& t = textures[o];
    if (t.empty()) continue;
    // The same image on several objects (one atlas for the whole character) is one layer.
    bool shared = false;
    for (size_t p = 0; p < o && !shared; ++p)
      if (textures[p].rgba == t.rgba && textures[p].width == t.width) out.object_layer[o] = out.object_layer[p], shared = true;
    if (shared) continue;
    std::vector<std::vector<uint8_t>> mips;
    OIIO::ImageBuf level = resized(to_linear(t), w, h);
    for (uint32_t m = 0; m < out.mip_levels; ++m) {
      const int mw = std::max(1, w >> m), mh = std::max(1, h >> m);
      level = resized(level, mw, mh);  // each level filtered from the one above, in linear light
      mips.push_back(to_srgb8(level));
    }
    out.levels.push_back(std::move(mips));
    out.object_layer[o] = static_cast<uint32_t>(out.levels.size());
  }
  return out;
}

}  // namespace speechface::render
