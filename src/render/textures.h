// The objects' base-colour textures as the layers of one texture array with mip chains:
// each resized to one size (the largest's, at most kMaxTextureSide) and filtered down in
// linear light, so the shading pass samples every material's texture from one binding.
#pragma once
#include <cstdint>
#include <vector>

#include "head/head_geometry.h"

namespace speechface::render {

inline constexpr int kMaxTextureSide = 4096;

struct TextureArrayTexels {
  uint32_t width = 1, height = 1, mip_levels = 1;
  std::vector<std::vector<std::vector<uint8_t>>> levels;  // [layer][mip]: RGBA8, sRGB-encoded
  std::vector<uint32_t> object_layer;  // per object: its layer + 1, 0 for none
};

// `textures` per object (or empty: no object is textured); `objects` the object count. With no
// texture at all, one white texel (the binding must hold an image).
TextureArrayTexels texture_array_texels(const std::vector<head::ObjectTexture>& textures, size_t objects);

}  // namespace speechface::render
