// Everything the GPU needs to deform and draw a head, flattened into arrays ready to
// upload: the control cage of every submesh, its difference shapes and jaw weights,
// and the OpenSubdiv-refined surface (stencils, triangles, UVs, vertex->face lists).
#pragma once
#include <glm/glm.hpp>

#include <span>
#include <string>
#include <vector>

namespace speechface::head {

// Objects (submeshes, one material each) a head may have: the renderer's material table.
inline constexpr size_t kMaxObjects = 16;

// An object's base-colour texture: 8-bit RGBA, sRGB-encoded, rows top to bottom (v = 1 at
// the top row, glTF's and OBJ's convention), sampled at the surface's UVs.
struct ObjectTexture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  bool empty() const { return rgba.empty(); }
};

struct HeadGeometry {
  // Control cage (all submeshes concatenated).
  std::vector<glm::vec3> base;      // B: the closed-mouth base face
  std::vector<float> jaw_weight;    // per control vertex, 0..1
  std::vector<float> lip_share;     // per control vertex, 0..1: how much of the lips' colour (rig lips); may be empty
  glm::vec3 jaw_pivot{0.0f};
  glm::vec3 jaw_axis{1.0f, 0.0f, 0.0f};  // unit; positive angle opens the mouth
  std::vector<float> jaw_degrees_per_weight;  // per component, for animations without a jaw track

  // Difference shapes, sparse, grouped by control vertex (CSR). Target t = 2q is
  // PCA'q+ (reached at weight_max[q]), t = 2q+1 is PCA'q- (reached at weight_min[q]);
  // t = 2 * components + s is the rig's named shape s (an eyelid closing).
  int components = 0;
  std::vector<float> weight_min, weight_max;  // per component; min < 0 < max
  std::vector<uint32_t> delta_offsets;        // base.size() + 1
  std::vector<glm::vec4> deltas;              // xyz: delta, w: target index
  std::vector<std::string> shape_names;       // the rig's named shapes, in target order
  size_t target_count() const { return 2 * static_cast<size_t>(components) + shape_names.size(); }

  // Refined surface (all submeshes concatenated).
  std::vector<uint32_t> stencil_offsets;  // refined vertices + 1
  std::vector<uint32_t> stencil_indices;  // into base
  std::vector<float> stencil_weights;
  std::vector<uint32_t> triangles;        // 3 per triangle, counter-clockwise from outside
  std::vector<uint32_t> triangle_object;  // object id per triangle
  // The shadow map's casters, on the same vertices: per part the faces of the level above
  // (head::Refined), or of two levels above where those stay within 0.2 % of the head's
  // size of the surface (head_loader.cpp).
  std::vector<uint32_t> coarse_triangles;
  std::vector<glm::vec2> uvs;             // per refined vertex (a seam vertex: its first corner's)
  std::vector<glm::vec2> corner_uvs;      // per triangle corner (3 per triangle): UV seams kept
  std::vector<ObjectTexture> object_textures;  // per object, or empty; an empty entry: untextured
  std::vector<uint32_t> vertex_face_offsets, vertex_faces;  // incident triangles per refined vertex

  std::vector<std::string> objects;  // object id -> name: skin, teeth_upper, teeth_lower, tongue, palate, eye_left, eye_right
  std::vector<glm::vec3> object_centre;  // per object: centre of its control vertices (eyes need it)

  size_t refined_count() const { return stencil_offsets.empty() ? 0 : stencil_offsets.size() - 1; }
  size_t triangle_count() const { return triangles.size() / 3; }
  // Throws Error when the arrays disagree (sizes, indices out of range).
  void validate() const;
};

// Per-target blend shares for a frame's weights: w >= 0 -> share of PCA'q+ = w / max,
// w < 0 -> share of PCA'q- = w / min (both >= 0), then the named shapes' shares as given
// (`shape_shares` in shape_names order; missing ones are 0). Size target_count().
std::vector<float> target_shares(const HeadGeometry& head, std::span<const float> weights,
                                 std::span<const float> shape_shares = {});

// The jaw angle that follows from a frame's weights, for animations without a jaw track:
// sum_q jaw_degrees_per_weight[q] * w_q, in radians (the jaw as the rig measured it).
float jaw_radians_from_weights(const HeadGeometry& head, std::span<const float> weights);
// The same rule on any degrees per weight (head::Rig's jaw.degrees_per_weight): the one place it is written.
float jaw_radians_from_weights(std::span<const float> degrees_per_weight, std::span<const float> weights);

// Fills vertex_face_offsets / vertex_faces from triangles (ascending triangle order).
void build_vertex_faces(HeadGeometry& head);

// CPU reference of morph + jaw on the control cage (the GPU passes 1 and 2).
std::vector<glm::vec3> deform_control_cpu(const HeadGeometry& head, std::span<const float> weights,
                                          float jaw_radians, std::span<const float> shape_shares = {});

}  // namespace speechface::head
