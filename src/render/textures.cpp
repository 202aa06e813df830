#include "render/textures.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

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

namespace {
// Display brightness (sRGB-encoded, Rec. 709 weights) of a pixel: pupil, iris and sclera are
// told apart as a viewer tells them, not in linear light where the iris is near black too. A
// transparent pixel is no part of the picture (MakeHuman's highlight disc is clear black): 1.
float display_luma(const head::ObjectTexture& t, int x, int y) {
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) + static_cast<std::size_t>(x));
  if (t.rgba[i + 3] < 128) return 1.0f;
  return (0.2126f * t.rgba[i] + 0.7152f * t.rgba[i + 1] + 0.0722f * t.rgba[i + 2]) / 255.0f;
}
constexpr float kPupilLuma = 0.08f;        // a pupil is near black; the darkest iris fibres are above
constexpr double kMinPupilShare = 2e-4;   // of the image's pixels: smaller dark specks are noise
}  // namespace

std::optional<IrisDisc> find_iris(const head::ObjectTexture& t) {
  const int w = t.width, h = t.height;
  if (t.empty() || w < 16 || h < 16) return std::nullopt;
  // The largest 4-connected blob of near-black pixels (a byte per pixel marks those seen).
  std::vector<uint8_t> seen(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  std::vector<int> stack;
  long best_area = 0;
  double best_x = 0, best_y = 0;
  for (int y0 = 0; y0 < h; ++y0)
    for (int x0 = 0; x0 < w; ++x0) {
      const int start = y0 * w + x0;
      if (seen[static_cast<std::size_t>(start)] != 0 || display_luma(t, x0, y0) >= kPupilLuma) continue;
      seen[static_cast<std::size_t>(start)] = 1;
      stack.assign(1, start);
      long area = 0;
      double sx = 0, sy = 0;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        const int x = i % w, y = i / w;
        ++area, sx += x, sy += y;
        for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const int j = ny * w + nx;
          if (seen[static_cast<std::size_t>(j)] != 0 || display_luma(t, nx, ny) >= kPupilLuma) continue;
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(j);
        }
      }
      if (area > best_area) best_area = area, best_x = sx / static_cast<double>(area), best_y = sy / static_cast<double>(area);
    }
  if (static_cast<double>(best_area) < kMinPupilShare * w * h) return std::nullopt;
  IrisDisc d;
  d.x = static_cast<float>(best_x + 0.5), d.y = static_cast<float>(best_y + 0.5);
  // The mean brightness of rings around the pupil, one pixel apart, out to the image's edge.
  const int rings = static_cast<int>(std::min({d.x, d.y, static_cast<float>(w) - d.x, static_cast<float>(h) - d.y}));
  std::vector<float> ring;
  for (int r = 0; r < rings; ++r) {
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 128; ++k) {
      const double a = 2.0 * 3.14159265358979 * k / 128.0;
      const int x = static_cast<int>(std::floor(d.x + r * std::cos(a))), y = static_cast<int>(std::floor(d.y + r * std::sin(a)));
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      sum += display_luma(t, x, y), ++n;
    }
    ring.push_back(n > 0 ? static_cast<float>(sum / n) : 0.0f);
  }
  // The pupil ends where the rings' mean brightness leaves black (its blob's area would count
  // the iris's darkest fibres touching it).
  const auto pupil_end = std::find_if(ring.begin(), ring.end(), [](float v) { return v >= kPupilLuma; });
  if (pupil_end == ring.end() || pupil_end == ring.begin()) return std::nullopt;
  d.pupil_radius = static_cast<float>(pupil_end - ring.begin());
  // The iris: the rings just outside the pupil; the sclera: the brightest ring within six
  // pupil radii (an iris is two to four pupils wide).
  const int iris_from = static_cast<int>(std::ceil(1.3f * d.pupil_radius)), iris_to = static_cast<int>(2.0f * d.pupil_radius);
  const int sclera_to = std::min(rings, static_cast<int>(6.0f * d.pupil_radius));
  if (iris_to >= sclera_to) return std::nullopt;
  std::vector<float> iris(ring.begin() + iris_from, ring.begin() + iris_to + 1);
  std::nth_element(iris.begin(), iris.begin() + static_cast<std::ptrdiff_t>(iris.size() / 2), iris.end());
  const float iris_level = iris[iris.size() / 2];
  const float sclera_level = *std::max_element(ring.begin() + iris_to, ring.begin() + sclera_to);
  if (sclera_level - iris_level < 0.2f) return std::nullopt;  // no bright sclera around it
  const float edge = iris_level + 0.5f * (sclera_level - iris_level);
  for (int r = iris_to; r < sclera_to; ++r)
    if (ring[static_cast<std::size_t>(r)] >= edge) {
      d.iris_radius = static_cast<float>(r);
      return d;
    }
  return std::nullopt;
}

head::ObjectTexture centred_iris(const head::ObjectTexture& t, const IrisDisc& d) {
  // The square whose half-width is the iris radius / (2 kIrisEdgeShare), whole pixels (no
  // resampling here: the texture array filters every layer to its size in linear light);
  // beyond the image's edge its border pixels repeat.
  const int half = std::max(1, static_cast<int>(std::lround(d.iris_radius / (2.0f * kIrisEdgeShare))));
  const int side = 2 * half, x0 = static_cast<int>(std::lround(d.x)) - half, y0 = static_cast<int>(std::lround(d.y)) - half;
  head::ObjectTexture out;
  out.width = out.height = side;
  out.rgba.resize(4 * static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int sx = std::clamp(x0 + x, 0, t.width - 1), sy = std::clamp(y0 + y, 0, t.height - 1);
      const std::size_t from = 4 * (static_cast<std::size_t>(sy) * static_cast<std::size_t>(t.width) + static_cast<std::size_t>(sx));
      const std::size_t to = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(side) + static_cast<std::size_t>(x));
      std::copy_n(t.rgba.begin() + static_cast<std::ptrdiff_t>(from), 4, out.rgba.begin() + static_cast<std::ptrdiff_t>(to));
    }
  return out;
}

}  // namespace speechface::render
