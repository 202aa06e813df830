// The head and its animation as one glTF 2.0 binary (.glb) that Blender, three.js and
// other tools play: the refined surface the renderer draws, one primitive per object
// (those no shape moves in a second mesh), the difference shapes as morph targets, the
// jaw as a joint of a two-joint skin, and the animation as morph-weight and jaw-rotation
// channels. Format: docs/export-format.md.
#pragma once
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include "head/head_geometry.h"
#include "scene/animation.h"

namespace speechface::exporter {

// A head ready to export: the renderer's geometry and the length of one of its units.
struct ExportHead {
  head::HeadGeometry geometry;
  double metres_per_unit = 0.001;  // glTF is in metres; rigs are in mm unless they say
  // Base-colour images by object (a rig's textures, PNG or JPEG: what glTF embeds), the
  // file's bytes as they are. Hair (brows, lashes) is exported alpha-masked by them.
  std::map<std::string, std::filesystem::path> textures;
};

// RIG: a rig folder (RIG/rig.json), a rig.json, or a bare OBJ mesh (in mm), refined at
// `level` like a scene's [render] subdivision. Errors name the file.
ExportHead load_export_head(const std::filesystem::path& rig, int level);

// "mm", "cm", "dm", "m": the metres in one unit. Throws Error for anything else.
double metres_per_unit(const std::string& units);

struct GltfStats {
  std::size_t bytes = 0, vertices = 0, triangles = 0;
  int primitives = 0, targets = 0, frames = 0;
};

// The .glb bytes. `anim` must have frames and at most the head's components (as the
// renderer, missing components are 0); without a jaw track the jaw angle follows the
// weights (head::jaw_radians_from_weights).
std::string gltf_binary(const ExportHead& head, const scene::Animation& anim, GltfStats* stats = nullptr);

// Reads RIG and ANIM, checks they fit, writes OUT (.glb) atomically.
GltfStats export_gltf(const std::filesystem::path& rig, const std::filesystem::path& anim,
                      const std::filesystem::path& out, int level);

}  // namespace speechface::exporter
