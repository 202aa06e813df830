// Turns control cages into the renderer's HeadGeometry: each part (skin, teeth, tongue,
// eyes ...) refined by OpenSubdiv at its own level, then concatenated.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "head/head_geometry.h"
#include "head/mesh.h"
#include "head/rig_file.h"

namespace speechface::head {

struct HeadPart {
  std::string name;  // becomes the object name (materials are chosen by it)
  head::Mesh cage;
  int level = 2;
  std::vector<int> source_vertex;  // per cage vertex, its index in the rig's cage (may be empty)
};

// Refines every part and concatenates them. No difference shapes and no jaw: a rig
// adds those on the control cage (rig/).
HeadGeometry build_head(const std::vector<HeadPart>& parts);

// A rig: one part per group (or per listed part), its difference shapes and jaw mapped
// onto every copy of each cage vertex.
HeadGeometry head_from_rig(const head::Rig& rig, int level);

// RIG/rig.json, or a bare OBJ mesh (a rig without shapes: one part per group).
HeadGeometry load_head(const std::filesystem::path& path, int level);
// A rig already read from `path` (errors name it).
HeadGeometry load_head(const head::Rig& rig, const std::filesystem::path& path, int level);

}  // namespace speechface::head
