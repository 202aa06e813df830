#include "head/subdiv.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include "core/error.h"

namespace speechface::head {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

using Index = std::uint32_t;

Index to_index(int i) { return static_cast<Index>(i); }

// The element types OpenSubdiv's templated interpolation expects (Clear + AddWithWeight).
struct Uv {
  float u = 0, v = 0;
  void Clear() { u = v = 0; }
  void AddWithWeight(const Uv& src, float weight) {
    u += weight * src.u;
    v += weight * src.v;
  }
};

struct PointRef {
  Eigen::Vector3f& p;
  void Clear() { p.setZero(); }
  void AddWithWeight(const Eigen::Vector3f& src, float weight) { p += weight * src; }
};
struct PointsOut {
  Eigen::Vector3f* points;
  PointRef operator[](int i) { return {points[i]}; }
};

void check_creases(const head::Mesh& cage, const std::vector<Crease>& creases) {
  if (creases.empty()) return;
  std::set<std::pair<int, int>> edges;
  const std::vector<int> offsets = cage.face_offsets();
  for (std::size_t f = 0; f < cage.face_sizes.size(); ++f)
    for (int c = offsets[f]; c < offsets[f + 1]; ++c) {
      const int next = c + 1 == offsets[f + 1] ? offsets[f] : c + 1;
      const int a = cage.face_vertices[static_cast<std::size_t>(c)];
      const int b = cage.face_vertices[static_cast<std::size_t>(next)];
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  for (std::size_t i = 0; i < creases.size(); ++i) {
    const Crease& crease = creases[i];
    const std::string name = "crease " + std::to_string(i) + " (" + std::to_string(crease.v0) +
                             "-" + std::to_string(crease.v1) + ")";
    if (!edges.count({std::min(crease.v0, crease.v1), std::max(crease.v0, crease.v1)}))
      throw Error(name + " is not an edge of the cage");
    if (!(crease.sharpness >= 0))
      throw Error(name + " has sharpness " + std::to_string(crease.sharpness) + ", expected >= 0");
  }
}

Sdc::Options sdc_options(const SubdivOptions& options) {
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(options.boundary == SubdivOptions::Boundary::EdgeOnly
                                      ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                      : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  switch (options.uv_interpolation) {
    case SubdivOptions::UvInterpolation::SmoothPinCorners:
      sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
      break;
    case SubdivOptions::UvInterpolation::LinearSeams:
      sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_BOUNDARIES);
      break;
    case SubdivOptions::UvInterpolation::Linear:
      sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_ALL);
      break;
  }
  return sdc;
}

// UVs of every level, refined one level at a time; returns the last level's values.
std::vector<Eigen::Vector2f> refine_uvs(const Far::TopologyRefiner& refiner,
                                        const head::Mesh& cage) {
  std::vector<Uv> values(cage.uvs.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = {cage.uvs[i].x(), cage.uvs[i].y()};
  const Far::PrimvarRefiner primvar(refiner);
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    std::vector<Uv> finer(static_cast<std::size_t>(refiner.GetLevel(level).GetNumFVarValues(0)));
    Uv* destination = finer.data();
    primvar.InterpolateFaceVarying(level, values.data(), destination, 0);
    values = std::move(finer);
  }
  std::vector<Eigen::Vector2f> uvs;
  uvs.reserve(values.size());
  for (const Uv& uv : values) uvs.emplace_back(uv.u, uv.v);
  return uvs;
}

// Stencils of the last level only, each a weighted sum of control vertices.
// Through the template factory: the Far::StencilTable wrapper downcasts to a type the
// factory never constructed (undefined behaviour that UBSan reports).
std::shared_ptr<const Far::StencilTableReal<float>> build_stencils(
    const Far::TopologyRefiner& refiner) {
  Far::StencilTableFactoryReal<float>::Options options;
  options.generateIntermediateLevels = false;
  options.generateOffsets = true;
  // Factorized (the default): every stencil a weighted sum of control vertices, not of the
  // previous level's vertices, so one pass turns the morphed cage into the refined surface.
  options.factorizeIntermediateLevels = true;
  // At level 0 the last level is the cage: ask for the (identity) control stencils.
  options.generateControlVerts = refiner.GetMaxLevel() == 0;
  return std::shared_ptr<const Far::StencilTableReal<float>>(
      Far::StencilTableFactoryReal<float>::Create(refiner, options));
}

// Vertex `v` of level `level`, followed down to the last level (its child at each).
int descendant(const Far::TopologyRefiner& refiner, int v, int level) {
  for (int l = level; l < refiner.GetMaxLevel(); ++l) v = refiner.GetLevel(l).GetVertexChildVertex(v);
  return v;
}

// The faces of level `above`, fanned from their first corner on the last level's
// vertices their corners become (each vertex's child, level after level).
std::vector<Index> triangles_from_level(const Far::TopologyRefiner& refiner, int above) {
  const Far::TopologyLevel& coarse = refiner.GetLevel(above);
  std::vector<Index> triangles;
  for (int f = 0; f < coarse.GetNumFaces(); ++f) {
    const Far::ConstIndexArray corners = coarse.GetFaceVertices(f);
    auto child = [&](int i) { return to_index(descendant(refiner, corners[i], above)); };
    for (int i = 1; i + 1 < corners.size(); ++i) triangles.insert(triangles.end(), {child(0), child(i), child(i + 1)});
  }
  return triangles;
}

// Refined::coarse_sag for the faces of level `above`, on the refined rest positions.
float sag_of_level(const Far::TopologyRefiner& refiner, int above, const std::vector<Eigen::Vector3f>& refined) {
  const Far::TopologyLevel& coarse = refiner.GetLevel(above);
  std::vector<float> sags;
  sags.reserve(static_cast<size_t>(coarse.GetNumFaces()));
  for (int f = 0; f < coarse.GetNumFaces(); ++f) {
    const Far::ConstIndexArray corners = coarse.GetFaceVertices(f);
    // The face's plane: through its corners' mean, normal to their polygon (Newell's).
    Eigen::Vector3f mean = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero();
    for (int i = 0; i < corners.size(); ++i) {
      const Eigen::Vector3f& p = refined[static_cast<size_t>(descendant(refiner, corners[i], above))];
      const Eigen::Vector3f& q = refined[static_cast<size_t>(descendant(refiner, corners[(i + 1) % corners.size()], above))];
      mean += p / static_cast<float>(corners.size());
      normal += p.cross(q);
    }
    const int centre = descendant(refiner, coarse.GetFaceChildVertex(f), above + 1);
    const float length = normal.norm();
    sags.push_back(length > 0.0f ? std::abs((refined[static_cast<size_t>(centre)] - mean).dot(normal / length)) : 0.0f);
  }
  if (sags.empty()) return 0.0f;
  const auto p90 = sags.begin() + static_cast<long>(sags.size() * 9 / 10);
  std::nth_element(sags.begin(), p90, sags.end());
  return *p90;
}

}  // namespace

Refined refine(const head::Mesh& cage, int level, const SubdivOptions& options) {
  if (level < 0 || level > kMaxSubdivLevel)
    throw Error("subdivision level " + std::to_string(level) + " is outside 0.." +
                std::to_string(kMaxSubdivLevel));
  head::validate(cage, "subdivision cage");
  // OpenSubdiv tolerates non-manifold input by sharpening it, but our triangles need one
  // consistent winding and the renderer a surface: refuse clearly instead.
  const head::MeshCheck check = head::check_mesh(cage);
  if (!check.refinable())
    throw Error("cannot subdivide the cage (" + std::to_string(cage.vertex_count()) +
                " vertices, " + std::to_string(cage.face_count()) + " faces): " + check.summary());
  if (check.unreferenced_vertices != 0)
    throw Error("cannot subdivide the cage: " + std::to_string(check.unreferenced_vertices) +
                " vertices belong to no face (head::extract drops them)");
  check_creases(cage, options.creases);

  std::vector<int> crease_pairs;
  std::vector<float> crease_weights;
  for (const Crease& crease : options.creases) {
    crease_pairs.insert(crease_pairs.end(), {crease.v0, crease.v1});
    crease_weights.push_back(crease.sharpness);
  }
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = cage.vertex_count();
  descriptor.numFaces = cage.face_count();
  descriptor.numVertsPerFace = cage.face_sizes.data();
  descriptor.vertIndicesPerFace = cage.face_vertices.data();
  descriptor.numCreases = static_cast<int>(crease_weights.size());
  descriptor.creaseVertexIndexPairs = crease_pairs.data();
  descriptor.creaseWeights = crease_weights.data();
  const bool with_uvs = !cage.face_uvs.empty();
  Far::TopologyDescriptor::FVarChannel uv_channel;
  uv_channel.numValues = static_cast<int>(cage.uvs.size());
  uv_channel.valueIndices = cage.face_uvs.data();
  descriptor.numFVarChannels = with_uvs ? 1 : 0;
  descriptor.fvarChannels = with_uvs ? &uv_channel : nullptr;

  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, sdc_options(options))));
  if (!refiner) throw Error("OpenSubdiv rejected the cage topology (see its message above)");
  Far::TopologyRefiner::UniformOptions uniform(level);
  uniform.fullTopologyInLastLevel = false;  // faces and UVs of the last level are enough
  refiner->RefineUniform(uniform);

  Refined out;
  out.level = level;
  out.control_vertices = cage.vertex_count();
  const Far::TopologyLevel& last = refiner->GetLevel(level);
  out.refined_vertices = last.GetNumVertices();

  // Triangles, fanned from each face's first corner; child faces keep their parent's
  // orientation in OpenSubdiv, so the winding is the cage's.
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    int cage_face = f;
    for (int l = level; l > 0; --l) cage_face = refiner->GetLevel(l).GetFaceParentFace(cage_face);
    const Far::ConstIndexArray corners = last.GetFaceVertices(f);
    Far::ConstIndexArray uv_corners;
    if (with_uvs) uv_corners = last.GetFaceFVarValues(f, 0);
    for (int i = 1; i + 1 < corners.size(); ++i) {
      out.triangles.insert(out.triangles.end(),
                           {to_index(corners[0]), to_index(corners[i]), to_index(corners[i + 1])});
      out.triangle_cage_face.push_back(to_index(cage_face));
      if (with_uvs)
        out.triangle_uv_indices.insert(
            out.triangle_uv_indices.end(),
            {to_index(uv_corners[0]), to_index(uv_corners[i]), to_index(uv_corners[i + 1])});
    }
  }
  if (level == 0) out.coarse_triangles = out.triangles;
  else out.coarse_triangles = triangles_from_level(*refiner, level - 1);
  if (level >= 2) out.coarser_triangles = triangles_from_level(*refiner, level - 2);
  if (with_uvs) out.uvs = refine_uvs(*refiner, cage);

  out.table = build_stencils(*refiner);
  if (!out.table || out.table->GetNumStencils() != out.refined_vertices)
    throw Error("OpenSubdiv built " + std::to_string(out.table ? out.table->GetNumStencils() : 0) +
                " stencils for " + std::to_string(out.refined_vertices) + " refined vertices");
  const auto& sizes = out.table->GetSizes();
  const auto& offsets = out.table->GetOffsets();
  out.stencil_offsets.reserve(sizes.size() + 1);
  for (std::size_t r = 0; r < sizes.size(); ++r)
    out.stencil_offsets.push_back(to_index(offsets[r]));
  out.stencil_offsets.push_back(to_index(offsets.empty() ? 0 : offsets.back() + sizes.back()));
  for (const int source : out.table->GetControlIndices())
    out.stencil_indices.push_back(to_index(source));
  // OpenSubdiv's weight array may carry unused slack after the last stencil; the CSR copy
  // holds exactly one weight per index (offsets address both arrays alike).
  const auto& weights = out.table->GetWeights();
  out.stencil_weights.assign(weights.begin(),
                             weights.begin() + static_cast<long>(out.stencil_indices.size()));

  if (level >= 2) {  // where there is a choice of casters
    std::vector<Eigen::Vector3f> rest(static_cast<size_t>(out.refined_vertices));
    apply_stencils_cpu(out, cage.positions, rest);
    out.coarse_sag = sag_of_level(*refiner, level - 1, rest);
    out.coarser_sag = sag_of_level(*refiner, level - 2, rest);
  }

  // Vertex -> triangles by a counting sort over triangles in order: ascending per vertex.
  out.vertex_face_offsets.assign(static_cast<std::size_t>(out.refined_vertices) + 1, 0);
  for (const Index v : out.triangles) ++out.vertex_face_offsets[v + 1];
  for (std::size_t v = 1; v < out.vertex_face_offsets.size(); ++v)
    out.vertex_face_offsets[v] += out.vertex_face_offsets[v - 1];
  out.vertex_faces.resize(out.triangles.size());
  std::vector<Index> fill(out.vertex_face_offsets.begin(), out.vertex_face_offsets.end() - 1);
  for (std::size_t c = 0; c < out.triangles.size(); ++c)
    out.vertex_faces[fill[out.triangles[c]]++] = static_cast<Index>(c / 3);
  return out;
}

void apply_stencils_cpu(const Refined& refined, std::span<const Eigen::Vector3f> control,
                        std::span<Eigen::Vector3f> out) {
  if (!refined.table) throw Error("apply_stencils_cpu: the Refined has no stencil table");
  if (control.size() != static_cast<std::size_t>(refined.control_vertices) ||
      out.size() != static_cast<std::size_t>(refined.refined_vertices))
    throw Error("apply_stencils_cpu: got " + std::to_string(control.size()) + " control and " +
                std::to_string(out.size()) + " refined positions, expected " +
                std::to_string(refined.control_vertices) + " and " +
                std::to_string(refined.refined_vertices));
  PointsOut destination{out.data()};
  refined.table->UpdateValues(control.data(), destination);
}

void gather_normals_cpu(const Refined& refined, std::span<const Eigen::Vector3f> positions,
                        std::span<Eigen::Vector3f> normals) {
  const auto count = static_cast<std::size_t>(refined.refined_vertices);
  if (positions.size() != count || normals.size() != count)
    throw Error("gather_normals_cpu: got " + std::to_string(positions.size()) + " positions and " +
                std::to_string(normals.size()) + " normals, expected " + std::to_string(count));
  // Two passes, as on the GPU: each triangle's (b - a) x (c - a) once, then the gather.
  const std::size_t triangles = refined.triangles.size() / 3;
  std::vector<Eigen::Vector3f> face_normals(triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    const Eigen::Vector3f& a = positions[refined.triangles[3 * t]];
    const Eigen::Vector3f& b = positions[refined.triangles[3 * t + 1]];
    const Eigen::Vector3f& c = positions[refined.triangles[3 * t + 2]];
    face_normals[t] = (b - a).cross(c - a);
  }
  for (std::size_t v = 0; v < count; ++v) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (auto k = refined.vertex_face_offsets[v]; k < refined.vertex_face_offsets[v + 1]; ++k)
      sum += face_normals[refined.vertex_faces[k]];
    const float length = sum.norm();
    normals[v] = length > 0 ? Eigen::Vector3f(sum / length) : Eigen::Vector3f::Zero();
  }
}

}  // namespace speechface::head
