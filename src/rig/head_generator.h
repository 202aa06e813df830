// The default head, built the way the paper built its own: a primitive sphere whose one
// pole sits inside the mouth and whose other pole is cut off at the neck, shaped into an
// adult head in millimetres. The rings around the mouth pole are the lip contours, the
// innermost rings continue inward as the oral cavity. Construction, dimensions and frame:
// docs/head-model.md.
// A head maker lives in rig/ (not head/, which reads heads) because it makes the marker
// binding the rig builder consumes (rig/binding.h): `speechface head make` is authoring.
#pragma once
#include <filesystem>
#include <utility>
#include <vector>

#include "rig/binding.h"
#include "head/followers.h"
#include "head/mesh.h"
#include "head/rig_file.h"

namespace speechface::rig {

struct HeadOptions {
  int meridians = 96;  // vertices on each ring around the mouth; a multiple of 4, >= 16
};

struct GeneratedHead {
  // Groups: skin, eye_left, eye_right, teeth_upper, teeth_lower, palate, tongue.
  // Frame: x to the subject's left, y up, z forward (the face looks along +z); origin at
  // the middle of the closed mouth line (stomion); units mm.
  head::Mesh mesh;
  // Skin vertices along the closed mouth line: (upper lip, lower lip) pairs from the
  // subject's left corner to the right one, corners excluded; and the two corners.
  std::vector<std::pair<int, int>> mouth_line;
  int mouth_corner_left = -1, mouth_corner_right = -1;
  // The paper's marker layout on the skin, face markers on the subject's left (+x) half.
  std::vector<MarkerPlacement> markers;
  // Named shapes on the mesh's vertices (the MakeHuman head's eyelids closing), written to
  // shapes.json beside head.obj; `rig build` carries them into the rig.
  std::vector<head::Shape> shapes;
  // ARKit's 52 blendshapes then Oculus' 15 visemes on the mesh's vertices (arkit.json; not in
  // the rig: `speechface arkit` solves their weights from the method's face).
  std::vector<head::Shape> arkit_shapes;
  // Vertices that follow the skin (the MakeHuman head's eyebrows and eyelashes), written to
  // followers.json beside head.obj; `rig build` spreads its difference shapes onto them.
  std::vector<head::Follower> followers;
};

// Deterministic: the same options give the same mesh, bit for bit, on one build.
GeneratedHead generate_head(const HeadOptions& options = {});

// Writes `folder`/head.obj and `folder`/binding.toml, and shapes.json when the head has
// shapes (atomically, creating the folder).
// head.obj + binding.toml (headed by `binding_comment`, the procedural head's when empty).
void write_head(const GeneratedHead& head, const std::filesystem::path& folder, const std::string& binding_comment = "");

}  // namespace speechface::rig
