// The objects' base-colour textures as the layers of one texture array with mip chains:
// each resized to one size (the largest's, at most kMaxTextureSide) and filtered down in
// linear light, so the shading pass samples every material's texture from one binding.
#pragma once
#include <cstdint>
#include <optional>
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

// An eye's texture as the shading pass reads it on an eye (shade.glsl, eye_texel: by the angle
// from the gaze axis, not by the mesh's UVs): a front view of one iris, centred on its pupil,
// the iris's edge kIrisEdgeShare of the width from the centre. Users' and MakeHuman's eye
// textures are front views, often two eyes and a highlight disc on one image
// (eyes-high-poly/brown_eye.png): find_iris finds the pupil (the largest near-black blob) and
// the iris's edge (where the ring's mean brightness rises half-way from the iris to the
// sclera); centred_iris cuts the square around it. nullopt: no pupil or no edge found.
inline constexpr float kIrisEdgeShare = 0.25f;
struct IrisDisc {
  float x = 0, y = 0;  // the pupil's centre, pixels from the top-left corner
  float pupil_radius = 0, iris_radius = 0;  // pixels
};
std::optional<IrisDisc> find_iris(const head::ObjectTexture& image);
head::ObjectTexture centred_iris(const head::ObjectTexture& image, const IrisDisc& disc);

}  // namespace speechface::render
