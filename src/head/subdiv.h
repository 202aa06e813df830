// Catmull-Clark refinement of a control cage with OpenSubdiv Far, done once per cage on the
// CPU. The result is what the renderer uploads: stencils (CSR) that turn morphed control
// positions into refined positions each frame, the refined triangles, refined UVs, and the
// vertex -> triangle adjacency of a deterministic normal gather. Formats: docs/subdiv.md.
#pragma once
#include <opensubdiv/version.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "head/mesh.h"

namespace OpenSubdiv::OPENSUBDIV_VERSION::Far {
template <typename REAL>
class StencilTableReal;
}

namespace speechface::head {

constexpr int kMaxSubdivLevel = 4;

struct Crease {
  int v0 = 0, v1 = 0;   // cage vertices of an edge of the cage
  float sharpness = 0;  // 0 smooth .. 10 infinitely sharp (OpenSubdiv's scale)
};

struct SubdivOptions {
  // How open borders (neck cut, mouth opening, eye holes) are treated. EdgeOnly keeps
  // boundary curves smooth everywhere; EdgeAndCorner also pins valence-2 boundary corners.
  enum class Boundary { EdgeOnly, EdgeAndCorner } boundary = Boundary::EdgeOnly;
  // How UVs interpolate. SmoothPinCorners (OpenSubdiv FVAR_LINEAR_CORNERS_ONLY, what DCC
  // tools call "smooth UVs, keep corners") smooths UVs like positions, seams included, and
  // pins only the corners of UV islands; LinearSeams keeps seams straight; Linear is bilinear.
  enum class UvInterpolation { SmoothPinCorners, LinearSeams, Linear };
  UvInterpolation uv_interpolation = UvInterpolation::SmoothPinCorners;
  std::vector<Crease> creases;
};

struct Refined {
  int level = 0;
  int control_vertices = 0;
  int refined_vertices = 0;
  // Refined faces (cage polygons at level 0, quads above), each fanned from its first
  // corner into triangles (v0 v1 v2)(v0 v2 v3)..., counter-clockwise like the cage.
  std::vector<std::uint32_t> triangles;
  std::vector<std::uint32_t> triangle_cage_face;  // per triangle: the cage face it refines
  // The faces of the level above, fanned the same way on the refined vertices their
  // corners become: the same surface with a quarter of the triangles, for passes whose
  // cost is per triangle and that need no fine detail (the shadow map). At level 0, the
  // triangles themselves.
  std::vector<std::uint32_t> coarse_triangles;
  // The same from two levels above (a sixteenth; empty below level 2).
  std::vector<std::uint32_t> coarser_triangles;
  // How far each of those falls from the refined surface (its rest shape): over its faces,
  // the 90th percentile of the distance from a face's centre on the refined surface to the
  // plane of its corners. Measured from level 2 up, where head::build_head chooses between
  // the two sets for the shadow casters; 0 below.
  float coarse_sag = 0.0f, coarser_sag = 0.0f;
  // UVs refined once here; they do not move with the morph. Indexed per triangle corner by
  // triangle_uv_indices (same layout as triangles), because UV seams split what the
  // positions keep whole. Both empty when the cage has no UVs.
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::uint32_t> triangle_uv_indices;
  // Stencils, CSR: refined vertex r = sum over k in [offsets[r], offsets[r+1]) of
  // weights[k] * control[indices[k]]. At level 0 they are the identity.
  std::vector<std::uint32_t> stencil_offsets;  // refined_vertices + 1
  std::vector<std::uint32_t> stencil_indices;
  std::vector<float> stencil_weights;
  // Per refined vertex r, its triangles in ascending index order:
  // vertex_faces[vertex_face_offsets[r] .. vertex_face_offsets[r+1]).
  std::vector<std::uint32_t> vertex_face_offsets;  // refined_vertices + 1
  std::vector<std::uint32_t> vertex_faces;
  // OpenSubdiv's own table, the reference apply_stencils_cpu uses.
  std::shared_ptr<const OpenSubdiv::OPENSUBDIV_VERSION::Far::StencilTableReal<float>> table;
};

// Throws Error when level is outside 0..kMaxSubdivLevel, the cage is not refinable
// (head::check_mesh: non-manifold or flipped edges, degenerate faces) or has unreferenced
// vertices, or a crease names no edge of the cage.
Refined refine(const head::Mesh& cage, int level, const SubdivOptions& options = {});

// refined = stencils(control), via Far::StencilTableReal<float>::UpdateValues (not the CSR copies),
// so a GPU implementation of the CSR arrays is checked against OpenSubdiv itself.
void apply_stencils_cpu(const Refined& refined, std::span<const Eigen::Vector3f> control,
                        std::span<Eigen::Vector3f> out);

// The normal gather the GPU pass mirrors: (b - a) x (c - a) once per triangle, then per
// refined vertex their sum (area-weighted) in vertex_faces order, normalized; zero where the sum
// vanishes. A fixed order of float additions, so the same input gives the same bits.
void gather_normals_cpu(const Refined& refined, std::span<const Eigen::Vector3f> positions,
                        std::span<Eigen::Vector3f> normals);

}  // namespace speechface::head
