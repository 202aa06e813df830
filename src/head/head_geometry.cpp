#include "head/head_geometry.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>

#include "core/error.h"

namespace speechface::head {

void HeadGeometry::validate() const {
  const size_t nc = base.size();
  auto fail = [](const std::string& what) { throw Error("head geometry: " + what); };
  if (nc == 0) fail("no control vertices");
  if (jaw_weight.size() != nc) fail("jaw weights do not match the control vertices");
  if (!lip_share.empty() && lip_share.size() != nc) fail("lip shares do not match the control vertices");
  if (delta_offsets.size() != nc + 1 || delta_offsets.back() != deltas.size())
    fail("difference-shape offsets do not match the control vertices");
  if (static_cast<int>(weight_min.size()) != components || static_cast<int>(weight_max.size()) != components)
    fail("component ranges do not match the component count");
  for (const glm::vec4& d : deltas)
    if (d.w < 0.0f || d.w >= static_cast<float>(target_count())) fail("a delta names a target out of range");
  const size_t nr = refined_count();
  if (nr == 0 || stencil_offsets.back() != stencil_indices.size() || stencil_weights.size() != stencil_indices.size())
    fail("stencil table is malformed");
  for (uint32_t i : stencil_indices)
    if (i >= nc) fail("a stencil refers to a control vertex out of range");
  if (triangles.empty() || triangles.size() % 3 || triangle_object.size() != triangles.size() / 3)
    fail("triangle arrays are malformed");
  for (uint32_t v : triangles)
    if (v >= nr) fail("a triangle refers to a refined vertex out of range");
  if (coarse_triangles.size() % 3) fail("coarse triangle array is malformed");
  for (uint32_t v : coarse_triangles)
    if (v >= nr) fail("a coarse triangle refers to a refined vertex out of range");
  for (uint32_t o : triangle_object)
    if (o >= objects.size()) fail("a triangle names an object out of range");
  if (objects.size() > kMaxObjects) fail("at most " + std::to_string(kMaxObjects) + " objects (submeshes) are supported");
  if (uvs.size() != nr) fail("UVs do not match the refined vertices");
  if (corner_uvs.size() != triangles.size()) fail("corner UVs do not match the triangles");
  if (!object_textures.empty() && object_textures.size() != objects.size()) fail("textures do not match the objects");
  for (const ObjectTexture& t : object_textures)
    if (!t.empty() && (t.width <= 0 || t.height <= 0 || t.rgba.size() != 4u * static_cast<size_t>(t.width) * static_cast<size_t>(t.height)))
      fail("a texture's texels do not match its size");
  if (vertex_face_offsets.size() != nr + 1 || vertex_face_offsets.back() != vertex_faces.size())
    fail("vertex->face lists are malformed");
  if (object_centre.size() != objects.size()) fail("object centres do not match the objects");
}

std::vector<float> target_shares(const HeadGeometry& head, std::span<const float> weights,
                                 std::span<const float> shape_shares) {
  std::vector<float> shares(head.target_count(), 0.0f);
  const size_t n = std::min(weights.size(), static_cast<size_t>(head.components));
  for (size_t q = 0; q < n; ++q) {
    const float w = weights[q];
    if (w >= 0.0f && head.weight_max[q] > 0.0f) shares[2 * q] = w / head.weight_max[q];
    if (w < 0.0f && head.weight_min[q] < 0.0f) shares[2 * q + 1] = w / head.weight_min[q];
  }
  const size_t first_shape = 2 * static_cast<size_t>(head.components);
  for (size_t s = 0; s < std::min(shape_shares.size(), head.shape_names.size()); ++s)
    shares[first_shape + s] = shape_shares[s];
  return shares;
}

float jaw_radians_from_weights(std::span<const float> degrees_per_weight, std::span<const float> weights) {
  double degrees = 0.0;
  for (size_t q = 0; q < std::min(weights.size(), degrees_per_weight.size()); ++q) degrees += degrees_per_weight[q] * weights[q];
  return static_cast<float>(degrees * 3.14159265358979323846 / 180.0);
}

float jaw_radians_from_weights(const HeadGeometry& head, std::span<const float> weights) {
  return jaw_radians_from_weights(head.jaw_degrees_per_weight, weights);
}

void build_vertex_faces(HeadGeometry& head) {
  const size_t nr = head.refined_count();
  std::vector<uint32_t> count(nr + 1, 0);
  for (uint32_t v : head.triangles) ++count[v + 1];
  for (size_t i = 0; i < nr; ++i) count[i + 1] += count[i];
  head.vertex_face_offsets = count;
  head.vertex_faces.assign(head.triangles.size(), 0);
  std::vector<uint32_t> cursor(count.begin(), count.end() - 1);
  for (size_t t = 0; t < head.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) head.vertex_faces[cursor[head.triangles[3 * t + k]]++] = static_cast<uint32_t>(t);
}

std::vector<glm::vec3> deform_control_cpu(const HeadGeometry& head, std::span<const float> weights,
                                          float jaw_radians, std::span<const float> shape_shares) {
  const std::vector<float> shares = target_shares(head, weights, shape_shares);
  std::vector<glm::vec3> out(head.base.size());
  for (size_t v = 0; v < head.base.size(); ++v) {
    glm::vec3 p = head.base[v];
    for (uint32_t i = head.delta_offsets[v]; i < head.delta_offsets[v + 1]; ++i)
      p += shares[static_cast<size_t>(head.deltas[i].w)] * glm::vec3(head.deltas[i]);
    const float a = jaw_radians * head.jaw_weight[v];
    if (a != 0.0f) p = head.jaw_pivot + glm::angleAxis(a, head.jaw_axis) * (p - head.jaw_pivot);
    out[v] = p;
  }
  return out;
}

}  // namespace speechface::head
