// Marker binding: where each corpus marker sits on a head mesh. A binding file (TOML,
// docs/head-model.md) gives every marker either a position (snapped to the nearest point of
// the mesh surface) or a face with barycentric coordinates; reading resolves both forms to
// a point on a face, so rigging code never searches the mesh again.
#pragma once
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <span>
#include <string>

#include "core/marker_layout.h"
#include <vector>

#include "head/mesh.h"

namespace speechface::rig {

// The paper's marker layout (core/marker_layout.h).
using speechface::face_marker_names;
using speechface::head_marker_names;

struct MarkerBinding {
  std::string name;
  int face = -1;                     // polygon index into head::Mesh::face_sizes
  Eigen::Vector3f barycentric{1, 0, 0};  // weights of `vertices`, summing to 1
  // The triangle of the face the weights refer to: corners 0, t+1, t+2 of the face's fan
  // (the fan head::Mesh faces are triangulated with everywhere), as mesh vertex indices.
  std::array<int, 3> vertices{0, 0, 0};
  Eigen::Vector3f position{0, 0, 0};  // the resolved point on the surface
};

// Reads a binding for `mesh`; markers come back in the layout's order (lip_upper ... head_4). A marker given by position resolves to the nearest surface
// point of the faces in the file's `snap_groups` (all faces when absent). Errors name
// file:line:column: unknown or repeated markers, unknown keys, faces out of range,
// barycentric weights that are negative or do not sum to 1.
std::vector<MarkerBinding> read_binding(const std::filesystem::path& path, const head::Mesh& mesh);

// The nearest point to `p` on the faces of the given group indices (all faces when empty).
MarkerBinding nearest_surface_point(const head::Mesh& mesh, const Eigen::Vector3f& p,
                                    std::span<const int> groups = {});

struct MarkerPlacement {
  std::string name;
  Eigen::Vector3f position;
  std::string note;  // written as a comment beside the marker (where it is, anatomically)
};

struct BindingHeader {
  std::string comment;   // lines written as # comments at the top
  std::string units;     // the mesh's units, e.g. "mm" (informational)
  std::string side;      // the half face the face markers are on: "left" or "right"
  std::vector<std::string> snap_groups;
};

// Writes a binding of positions (deterministic text, atomically).
void write_binding(const std::filesystem::path& path, const BindingHeader& header,
                   std::span<const MarkerPlacement> markers);

}  // namespace speechface::rig
