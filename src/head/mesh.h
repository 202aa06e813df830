// A polygon mesh with named face groups: the control cages of the head and its submeshes.
// OBJ in (tinyobjloader, polygons kept as they are, never triangulated) and out.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace speechface::head {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<int> face_sizes;      // corners per face (3 or more)
  std::vector<int> face_vertices;   // corners of all faces, concatenated, into positions
  std::vector<int> face_uvs;        // same layout as face_vertices, into uvs; empty if no UVs
  std::vector<int> face_group;      // per face, into groups
  std::vector<std::string> groups;  // in order of first use by a face

  int face_count() const { return static_cast<int>(face_sizes.size()); }
  int vertex_count() const { return static_cast<int>(positions.size()); }
  // Offset of each face's first corner in face_vertices (face_count()+1 entries).
  std::vector<int> face_offsets() const;
  // Index of the group called `name`, or -1.
  int group_index(const std::string& name) const;
};

// Throws Error("what: ...") when the arrays disagree (sizes, indices out of range).
void validate(const Mesh& mesh, const std::string& what);

// Reads v, vt, f, g and o records; normals, materials and other records are ignored.
// A group is the name of the last `g` (several names joined with one space) or, before
// any `g` in an object, the `o` name; faces before either belong to group "default".
// UVs are kept when every face has them. Errors name file:line.
Mesh read_obj(const std::filesystem::path& path);

// Deterministic OBJ text (shortest round-trip floats, faces in order, a `g` line where
// the group changes), written atomically.
void write_obj(const std::filesystem::path& path, const Mesh& mesh);

// A sub-mesh: the kept faces in their original order, their vertices (and UVs) renumbered
// in ascending original order, only the groups still used.
struct Extracted {
  Mesh mesh;
  std::vector<int> original_vertex;  // per new vertex, its index in the source mesh
  std::vector<int> original_face;    // per new face, its index in the source mesh
};
Extracted extract(const Mesh& mesh, const std::function<bool(int face)>& keep_face);

// Faces of the named groups (Error on an unknown name) whose every vertex passes
// `keep_vertex` (all vertices when empty), e.g. the head: {"body"}, y > 6.0.
Extracted extract_groups(const Mesh& mesh, std::span<const std::string> groups,
                         const std::function<bool(const Eigen::Vector3f&)>& keep_vertex = {});

// Topology report. Edges are undirected vertex pairs; a manifold edge has one or two faces
// that traverse it in opposite directions.
struct MeshCheck {
  int edges = 0;
  int boundary_edges = 0;           // used by one face
  int non_manifold_edges = 0;       // used by three or more faces
  int inconsistent_edges = 0;       // two faces traverse it the same way (flipped winding)
  int non_manifold_vertices = 0;    // faces around it form several fans ("bow tie")
  std::vector<int> boundary_loops;  // edges per hole (connected boundary), largest first
  int degenerate_faces = 0;         // fewer than 3 distinct vertices, or zero area
  int unreferenced_vertices = 0;
  std::vector<std::string> examples;  // first few problems, with vertex/face indices

  // True when Catmull-Clark refinement can take the mesh: every edge manifold and
  // consistently oriented, no degenerate faces. Holes and bow ties are allowed.
  bool refinable() const {
    return non_manifold_edges == 0 && inconsistent_edges == 0 && degenerate_faces == 0;
  }
  std::string summary() const;  // one line of counts, then the examples
};
MeshCheck check_mesh(const Mesh& mesh);

}  // namespace speechface::head
