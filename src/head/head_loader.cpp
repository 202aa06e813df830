#include "head/head_loader.h"

#include <Eigen/Core>

#include "core/error.h"
#include "head/subdiv.h"

namespace speechface::head {

namespace {

// The shadow map's casters may lie this far off the surface (Refined::coarser_sag, a 90th
// percentile), as a share of the whole head's size: 0.2 % is 0.76 mm on the default head,
// 1.7 times the shadow lookup's offset along the normal at the default map size (two
// texels, 0.45 mm; render/head_renderer.cpp). The default head's skin from its cage passes
// (0.40 mm; the tests' MakeHuman rig's 0.47), its eyes, mouth, teeth and tongue (0.86-1.19
// mm) do not. At level 2 the skin then casts from its cage's faces, a quarter of the level
// above's: the shadow pass 9.0 -> 5.7 ms on BM_HeadFrame/2, and make demo's frame 40 as close
// to a 4096-texel reference render as before (RMS 0.0034 against 0.0032 in sRGB).
constexpr float kCasterSagShare = 0.002f;

// The head's size: its cages' bounding box diagonal.
float head_diagonal(const std::vector<HeadPart>& parts) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  for (const HeadPart& part : parts)
    for (const Eigen::Vector3f& p : part.cage.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return hi.x() >= lo.x() ? (hi - lo).norm() : 0.0f;
}

}  // namespace

HeadGeometry build_head(const std::vector<HeadPart>& parts) {
  HeadGeometry head;
  head.stencil_offsets.push_back(0);
  const float caster_sag = kCasterSagShare * head_diagonal(parts);
  for (const HeadPart& part : parts) {
    const head::Refined r = head::refine(part.cage, part.level);
    const uint32_t control0 = static_cast<uint32_t>(head.base.size());
    const uint32_t refined0 = static_cast<uint32_t>(head.refined_count());
    const uint32_t object = static_cast<uint32_t>(head.objects.size());

    glm::vec3 centre(0.0f);
    for (const Eigen::Vector3f& p : part.cage.positions) {
      head.base.emplace_back(p.x(), p.y(), p.z());
      centre += glm::vec3(p.x(), p.y(), p.z());
    }
    head.objects.push_back(part.name);
    head.object_centre.push_back(centre / static_cast<float>(std::max<size_t>(part.cage.positions.size(), 1)));

    const uint32_t stencil0 = static_cast<uint32_t>(head.stencil_indices.size());
    for (size_t v = 1; v < r.stencil_offsets.size(); ++v) head.stencil_offsets.push_back(stencil0 + r.stencil_offsets[v]);
    for (uint32_t i : r.stencil_indices) head.stencil_indices.push_back(control0 + i);
    head.stencil_weights.insert(head.stencil_weights.end(), r.stencil_weights.begin(), r.stencil_weights.end());
    for (uint32_t v : r.triangles) head.triangles.push_back(refined0 + v);
    const bool coarser = !r.coarser_triangles.empty() && r.coarser_sag <= caster_sag;
    for (uint32_t v : coarser ? r.coarser_triangles : r.coarse_triangles) head.coarse_triangles.push_back(refined0 + v);
    head.triangle_object.insert(head.triangle_object.end(), r.triangles.size() / 3, object);

    // UVs are face-varying in OpenSubdiv; the renderer reads one per refined vertex, so a
    // vertex on a UV seam takes the UV of its first corner. (No texture reads them yet.)
    std::vector<glm::vec2> uv(static_cast<size_t>(r.refined_vertices), glm::vec2(0.0f));
    std::vector<bool> set(uv.size(), false);
    for (size_t c = 0; c < r.triangle_uv_indices.size(); ++c) {
      const uint32_t v = r.triangles[c];
      if (!set[v]) {
        const Eigen::Vector2f& t = r.uvs[r.triangle_uv_indices[c]];
        uv[v] = glm::vec2(t.x(), t.y());
        set[v] = true;
      }
    }
    head.uvs.insert(head.uvs.end(), uv.begin(), uv.end());
    for (size_t c = 0; c < r.triangles.size(); ++c) {
      const Eigen::Vector2f t = c < r.triangle_uv_indices.size() ? r.uvs[r.triangle_uv_indices[c]] : Eigen::Vector2f::Zero();
      head.corner_uvs.emplace_back(t.x(), t.y());
    }
  }
  head.jaw_weight.assign(head.base.size(), 0.0f);
  head.lip_share.assign(head.base.size(), 0.0f);
  head.delta_offsets.assign(head.base.size() + 1, 0);
  build_vertex_faces(head);
  head.validate();
  return head;
}

HeadGeometry head_from_rig(const head::Rig& rig, int level) {
  std::vector<head::RigPart> wanted = rig.parts;
  if (wanted.empty())
    for (const std::string& g : rig.cage.groups) wanted.push_back({g, 4});
  std::vector<HeadPart> parts;
  for (const head::RigPart& p : wanted) {
    const std::string names[] = {p.group};
    head::Extracted e = head::extract_groups(rig.cage, names);
    if (e.mesh.face_count() == 0) continue;
    parts.push_back({p.group, std::move(e.mesh), std::min(level, p.max_level), std::move(e.original_vertex)});
  }
  if (parts.empty()) throw Error("the rig has no faces");
  if (parts.size() > kMaxObjects)
    throw Error(std::to_string(parts.size()) + " parts; the renderer draws at most " + std::to_string(kMaxObjects) + " objects");
  HeadGeometry head = build_head(parts);

  // Every copy of a rig vertex (parts may share vertices) moves with it.
  std::vector<std::vector<uint32_t>> copies(static_cast<size_t>(rig.cage.vertex_count()));
  uint32_t offset = 0;
  for (const HeadPart& part : parts) {
    for (size_t i = 0; i < part.source_vertex.size(); ++i)
      copies[static_cast<size_t>(part.source_vertex[i])].push_back(offset + static_cast<uint32_t>(i));
    offset += static_cast<uint32_t>(part.cage.positions.size());
  }
  head.components = rig.components;
  head.weight_min = rig.weight_min;
  head.weight_max = rig.weight_max;
  std::vector<std::vector<glm::vec4>> per_vertex(head.base.size());
  for (const head::Target& t : rig.targets) {
    const float target = static_cast<float>(2 * t.component + (t.positive ? 0 : 1));
    for (size_t k = 0; k < t.vertices.size(); ++k)
      for (uint32_t g : copies[static_cast<size_t>(t.vertices[k])])
        per_vertex[g].push_back(glm::vec4(t.deltas[k].x(), t.deltas[k].y(), t.deltas[k].z(), target));
  }
  for (size_t s = 0; s < rig.shapes.size(); ++s) {
    const head::Shape& shape = rig.shapes[s];
    const float target = static_cast<float>(2 * rig.components) + static_cast<float>(s);
    head.shape_names.push_back(shape.name);
    for (size_t k = 0; k < shape.vertices.size(); ++k)
      for (uint32_t g : copies[static_cast<size_t>(shape.vertices[k])])
        per_vertex[g].push_back(glm::vec4(shape.deltas[k].x(), shape.deltas[k].y(), shape.deltas[k].z(), target));
  }
  head.deltas.clear();
  head.delta_offsets.assign(1, 0);
  for (const auto& list : per_vertex) {
    head.deltas.insert(head.deltas.end(), list.begin(), list.end());
    head.delta_offsets.push_back(static_cast<uint32_t>(head.deltas.size()));
  }
  head.jaw_pivot = glm::vec3(rig.jaw.pivot.x(), rig.jaw.pivot.y(), rig.jaw.pivot.z());
  head.jaw_axis = glm::vec3(rig.jaw.axis.x(), rig.jaw.axis.y(), rig.jaw.axis.z());
  head.jaw_degrees_per_weight = rig.jaw.degrees_per_weight;
  for (size_t k = 0; k < rig.jaw.vertices.size(); ++k)
    for (uint32_t g : copies[static_cast<size_t>(rig.jaw.vertices[k])]) head.jaw_weight[g] = rig.jaw.weights[k];
  for (size_t k = 0; k < rig.lips.vertices.size(); ++k)
    for (uint32_t g : copies[static_cast<size_t>(rig.lips.vertices[k])]) head.lip_share[g] = rig.lips.weights[k];
  head.validate();
  return head;
}

HeadGeometry load_head(const std::filesystem::path& path, int level) {
  head::Rig rig;
  if (path.extension() == ".json") {
    rig = head::read_rig(path);
  } else if (path.extension() == ".obj") {
    rig.cage = head::read_obj(path);
  } else {
    fail_in_file(path, "expected a rig (rig.json) or an OBJ mesh");
  }
  return load_head(rig, path, level);
}

HeadGeometry load_head(const head::Rig& rig, const std::filesystem::path& path, int level) {
  try {
    return head_from_rig(rig, level);
  } catch (const Error& e) {
    fail_in_file(path, e.what());
  }
}

}  // namespace speechface::head
