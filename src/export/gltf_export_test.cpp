// The exporter checked the way a user's tool sees its file: parsed back by tinygltf's
// loader, evaluated like a glTF viewer (morph, then skin), and compared with the
// renderer's own CPU reference (head::deform_control_cpu, then the stencils).
#include "export/gltf_export.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "fixtures/makehuman_rig.h"
#include "head/head_loader.h"
#include "scene/animation.h"
#include "testing.h"
#include "scene/materials.h"

namespace speechface {
namespace fs = std::filesystem;

namespace {
const fs::path kSource = SPEECHFACE_SOURCE_DIR;

tinygltf::Model parse_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size())))
    throw Error("tinygltf could not load the export: " + err);
  EXPECT_EQ(warn, "");
  return model;
}

// The objects an export carries: all but the hidden ones (the hair, shown only when a scene asks).
size_t exported_objects(const head::HeadGeometry& g) {
  size_t n = 0;
  for (const scene::Material& m : scene::materials_for(g.objects, scene::HeadSettings{})) n += !m.hidden;
  return n;
}

double component(const unsigned char* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t u;
      std::memcpy(&u, p, 2);
      return u;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t u;
      std::memcpy(&u, p, 4);
      return u;
    }
    default: throw Error("unexpected component type " + std::to_string(type));
  }
}

// An accessor's values, count * components of its type: zeros without a buffer view,
// then the dense data, then the sparse substitutions (glTF 2.0, 3.6.2.3).
std::vector<double> values(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(index));
  const size_t nc = static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)));
  const size_t size = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
  std::vector<double> out(a.count * nc, 0.0);
  if (a.bufferView >= 0) {
    const tinygltf::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
    const unsigned char* base = m.buffers.at(static_cast<size_t>(v.buffer)).data.data() + v.byteOffset + a.byteOffset;
    const size_t stride = static_cast<size_t>(a.ByteStride(v));
    for (size_t i = 0; i < a.count; ++i)
      for (size_t c = 0; c < nc; ++c) out[i * nc + c] = component(base + i * stride + c * size, a.componentType);
  }
  if (a.sparse.isSparse) {
    const tinygltf::BufferView& iv = m.bufferViews.at(static_cast<size_t>(a.sparse.indices.bufferView));
    const tinygltf::BufferView& vv = m.bufferViews.at(static_cast<size_t>(a.sparse.values.bufferView));
    const unsigned char* ib = m.buffers.at(static_cast<size_t>(iv.buffer)).data.data() + iv.byteOffset +
                              static_cast<size_t>(a.sparse.indices.byteOffset);
    const unsigned char* vb = m.buffers.at(static_cast<size_t>(vv.buffer)).data.data() + vv.byteOffset +
                              static_cast<size_t>(a.sparse.values.byteOffset);
    const size_t isize =
        static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.sparse.indices.componentType)));
    for (size_t k = 0; k < static_cast<size_t>(a.sparse.count); ++k) {
      const size_t i = static_cast<size_t>(component(ib + k * isize, a.sparse.indices.componentType));
      for (size_t c = 0; c < nc; ++c) out[i * nc + c] = component(vb + (k * nc + c) * size, a.componentType);
    }
  }
  return out;
}

std::vector<glm::vec3> vec3s(const tinygltf::Model& m, int index) {
  const std::vector<double> v = values(m, index);
  std::vector<glm::vec3> out;
  for (size_t i = 0; i + 2 < v.size(); i += 3)
    out.emplace_back(static_cast<float>(v[i]), static_cast<float>(v[i + 1]), static_cast<float>(v[i + 2]));
  return out;
}

// The output of the animation channel on (node, path) at key n.
std::vector<double> key(const tinygltf::Model& m, int node, const std::string& path, size_t n) {
  for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels) {
    if (c.target_node != node || c.target_path != path) continue;
    const tinygltf::AnimationSampler& s = m.animations[0].samplers.at(static_cast<size_t>(c.sampler));
    const std::vector<double> out = values(m, s.output);
    const size_t keys = m.accessors.at(static_cast<size_t>(s.input)).count;
    const size_t per_key = out.size() / keys;
    return {out.begin() + static_cast<std::ptrdiff_t>(n * per_key),
            out.begin() + static_cast<std::ptrdiff_t>((n + 1) * per_key)};
  }
  return {};
}

// A node's world matrix with the animation's key n applied to rotations and translations.
glm::mat4 world(const tinygltf::Model& m, int node, size_t n) {
  const tinygltf::Node& nd = m.nodes.at(static_cast<size_t>(node));
  glm::mat4 local(1.0f);
  std::vector<double> t = key(m, node, "translation", n), r = key(m, node, "rotation", n);
  if (t.empty()) t = nd.translation;
  if (r.empty()) r = nd.rotation;
  if (t.size() == 3)
    local = glm::translate(local, glm::vec3(static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2])));
  if (r.size() == 4)
    local *= glm::mat4_cast(glm::quat(static_cast<float>(r[3]), static_cast<float>(r[0]), static_cast<float>(r[1]),
                                      static_cast<float>(r[2])));
  EXPECT_TRUE(nd.scale.empty() && nd.matrix.empty()) << "node " << nd.name << " has a scale or matrix";
  for (size_t p = 0; p < m.nodes.size(); ++p)
    for (int child : m.nodes[p].children)
      if (child == node) return world(m, static_cast<int>(p), n) * local;
  return local;
}

struct PrimitiveFrame {
  const tinygltf::Primitive* primitive = nullptr;
  std::string object;  // the material's name is the object's
  std::vector<glm::vec3> positions;
};

// Every primitive's vertex positions at key n as a glTF viewer computes them: base plus
// weighted morph-target deltas, then linear-blend skinning with the joints at key n.
std::vector<PrimitiveFrame> gltf_frame(const tinygltf::Model& m, size_t n) {
  std::vector<PrimitiveFrame> out;
  for (size_t node_index = 0; node_index < m.nodes.size(); ++node_index) {
    const tinygltf::Node& node = m.nodes[node_index];
    if (node.mesh < 0) continue;
    const tinygltf::Mesh& mesh = m.meshes.at(static_cast<size_t>(node.mesh));
    std::vector<double> weights = key(m, static_cast<int>(node_index), "weights", n);
    if (weights.empty()) weights = mesh.weights;
    const tinygltf::Skin& skin = m.skins.at(static_cast<size_t>(node.skin));
    const std::vector<double> ibm = values(m, skin.inverseBindMatrices);
    std::vector<glm::mat4> joint;
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      float f[16];
      for (size_t k = 0; k < 16; ++k) f[k] = static_cast<float>(ibm[16 * j + k]);
      joint.push_back(world(m, skin.joints[j], n) * glm::make_mat4(f));
    }
    for (const tinygltf::Primitive& p : mesh.primitives) {
      std::vector<glm::vec3> pos = vec3s(m, p.attributes.at("POSITION"));
      for (size_t t = 0; t < p.targets.size(); ++t) {
        const std::vector<glm::vec3> d = vec3s(m, p.targets[t].at("POSITION"));
        for (size_t v = 0; v < pos.size(); ++v) pos[v] += static_cast<float>(weights.at(t)) * d[v];
      }
      const std::vector<double> joints = values(m, p.attributes.at("JOINTS_0")), w = values(m, p.attributes.at("WEIGHTS_0"));
      for (size_t v = 0; v < pos.size(); ++v) {
        glm::mat4 blend(0.0f);
        for (size_t k = 0; k < 4; ++k)
          blend += static_cast<float>(w[4 * v + k]) * joint.at(static_cast<size_t>(joints[4 * v + k]));
        pos[v] = glm::vec3(blend * glm::vec4(pos[v], 1.0f));
      }
      out.push_back({&p, m.materials.at(static_cast<size_t>(p.material)).name, std::move(pos)});
    }
  }
  return out;
}

// The renderer's refined surface for a face state: morph + jaw on the cage, then stencils.
std::vector<glm::vec3> renderer_frame(const head::HeadGeometry& head, const scene::FaceState& face) {
  const std::vector<glm::vec3> control = head::deform_control_cpu(head, face.weights, face.jaw_radians);
  std::vector<glm::vec3> refined(head.refined_count(), glm::vec3(0.0f));
  for (size_t r = 0; r < refined.size(); ++r)
    for (uint32_t k = head.stencil_offsets[r]; k < head.stencil_offsets[r + 1]; ++k)
      refined[r] += head.stencil_weights[k] * control[head.stencil_indices[k]];
  return refined;
}

// An animation that sweeps every component through both signs within the rig's range,
// with or without a jaw track.
scene::Animation sweep(const head::HeadGeometry& head, int frames, bool with_jaw) {
  scene::Animation a;
  a.components = head.components;
  a.has_jaw = with_jaw;
  for (int n = 0; n < frames; ++n) {
    scene::FaceState f;
    for (int q = 0; q < head.components; ++q) {
      const float phase = std::fmod(static_cast<float>(n + q) / static_cast<float>(frames), 1.0f);
      f.weights.push_back(phase < 0.5f ? 2.0f * phase * head.weight_max[static_cast<size_t>(q)]
                                       : 2.0f * (phase - 0.5f) * head.weight_min[static_cast<size_t>(q)]);
    }
    if (with_jaw) f.jaw_radians = 0.2f * static_cast<float>(n) / static_cast<float>(frames);
    a.frames.push_back(f);
  }
  return a;
}

// Where glTF's jaw and the renderer's can differ. The renderer turns every cage vertex
// i by angle a * w_i about the pivot, then refines: r = sum_i s_i R(a w_i) q_i (q about the
// pivot). glTF refines first and blends the root and jaw transforms with the refined
// weight w = sum_i s_i w_i: g = ((1 - w) I + w R(a)) q, q = sum_i s_i q_i. Per refined
// vertex |r - g| <= |a| sum |s_i| |w_i - w| |q_i - q|      (cage weights that differ)
//                 + a^2 / 2 (sum |s_i| (w_i - w)^2 + w (1 - w)) |q|   (blend vs rotation),
// zero where the stencil's cage vertices share one weight of 0 or 1 (rigid parts).
std::vector<double> skinning_bound(const head::HeadGeometry& head, const scene::FaceState& face) {
  const std::vector<glm::vec3> morphed = head::deform_control_cpu(head, face.weights, 0.0f);
  const double a = std::abs(static_cast<double>(face.jaw_radians));
  std::vector<double> bound(head.refined_count(), 0.0);
  for (size_t r = 0; r < bound.size(); ++r) {
    double w = 0.0;
    glm::dvec3 q(0.0);
    for (uint32_t k = head.stencil_offsets[r]; k < head.stencil_offsets[r + 1]; ++k) {
      w += head.stencil_weights[k] * head.jaw_weight[head.stencil_indices[k]];
      q += static_cast<double>(head.stencil_weights[k]) * glm::dvec3(morphed[head.stencil_indices[k]] - head.jaw_pivot);
    }
    double first = 0.0, spread = 0.0;
    for (uint32_t k = head.stencil_offsets[r]; k < head.stencil_offsets[r + 1]; ++k) {
      const double s = std::abs(static_cast<double>(head.stencil_weights[k]));
      const double dw = head.jaw_weight[head.stencil_indices[k]] - w;
      first += s * std::abs(dw) * glm::length(glm::dvec3(morphed[head.stencil_indices[k]] - head.jaw_pivot) - q);
      spread += s * dw * dw;
    }
    bound[r] = a * first + 0.5 * a * a * (spread + std::max(0.0, w * (1.0 - w))) * glm::length(q);
  }
  return bound;
}

struct FrameComparison {
  double head_size = 0.0;        // diagonal of the frame's bounding box, metres
  double rigid_error = 0.0;      // largest error where the jaw turns the cage rigidly (bound 0)
  double max_error = 0.0;        // largest error anywhere
  double max_over_bound = 0.0;   // largest error - skinning bound (float noise only)
  size_t vertices = 0, rigid = 0;
};

// Compares key n of the export with the renderer's frame n, vertex by vertex (primitive
// vertices are matched to refined vertices through the index buffers).
FrameComparison compare_frame(const exporter::ExportHead& head, const scene::Animation& anim, size_t n) {
  const tinygltf::Model m = parse_glb(exporter::gltf_binary(head, anim));
  scene::FaceState face = anim.frames.at(n);
  if (!anim.has_jaw) face.jaw_radians = head::jaw_radians_from_weights(head.geometry, face.weights);
  const std::vector<glm::vec3> want = renderer_frame(head.geometry, face);
  const std::vector<double> bound = skinning_bound(head.geometry, face);
  const std::vector<PrimitiveFrame> got = gltf_frame(m, n);
  const head::HeadGeometry& g = head.geometry;
  const double unit = head.metres_per_unit;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : want) lo = glm::min(lo, p), hi = glm::max(hi, p);
  FrameComparison c;
  c.head_size = glm::length(hi - lo) * unit;
  EXPECT_EQ(got.size(), exported_objects(g));
  std::vector<bool> seen(g.refined_count(), false);
  for (const PrimitiveFrame& p : got) {
    const size_t object = static_cast<size_t>(std::find(g.objects.begin(), g.objects.end(), p.object) - g.objects.begin());
    EXPECT_LT(object, g.objects.size()) << p.object;
    const std::vector<double> local = values(m, p.primitive->indices);
    std::vector<uint32_t> refined;
    for (size_t t = 0; t < g.triangle_count(); ++t)
      if (g.triangle_object[t] == object)
        for (size_t k = 0; k < 3; ++k) refined.push_back(g.triangles[3 * t + k]);
    EXPECT_EQ(local.size(), refined.size()) << p.object;
    for (size_t k = 0; k < std::min(local.size(), refined.size()); ++k) {
      const uint32_t r = refined[k];
      const double error = glm::length(p.positions.at(static_cast<size_t>(local[k])) - want[r] * static_cast<float>(unit));
      c.max_error = std::max(c.max_error, error);
      c.max_over_bound = std::max(c.max_over_bound, error - bound[r] * unit);
      if (bound[r] == 0.0) c.rigid_error = std::max(c.rigid_error, error);
      if (!seen[r]) c.rigid += bound[r] == 0.0, seen[r] = true;
    }
    c.vertices += p.positions.size();
  }
  return c;
}

}  // namespace

void expect_frames_match(const exporter::ExportHead& head, const char* what) {
  for (bool with_jaw : {false, true}) {
    const scene::Animation anim = sweep(head.geometry, 6, with_jaw);
    for (size_t n : {size_t{1}, size_t{5}}) {
      const FrameComparison c = compare_frame(head, anim, n);
      std::printf("%s, %s, frame %zu: %zu of %zu vertices rigid (max error %.2g m), max error %.2g m, head %.3g m\n", what,
                  with_jaw ? "jaw track" : "jaw from weights", n, c.rigid, c.vertices, c.rigid_error, c.max_error,
                  c.head_size);
      EXPECT_GT(c.rigid, 0u);
      EXPECT_LT(c.rigid_error, 1e-4 * c.head_size) << what << ", frame " << n;
      EXPECT_LT(c.max_over_bound, 1e-4 * c.head_size) << what << ", frame " << n;
    }
  }
}

TEST(GltfExport, DefaultHeadFramesMatchTheRenderer) {
  expect_frames_match(exporter::load_export_head(kSource / "assets/head/rig", 1), "default head");
}

TEST(GltfExport, MakeHumanHeadFramesMatchTheRenderer) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  const head::Rig rig = testing::makehuman_head_rig(data);
  exporter::ExportHead head;
  head.metres_per_unit = exporter::metres_per_unit(rig.units);
  head.geometry = head::head_from_rig(rig, 2);
  expect_frames_match(head, "MakeHuman head");
}

// Issue 32: the shipped rig's textures travel into the glTF (embedded, as the files' own
// bytes), the textured objects' colour is the texture's, and the brows and lashes are masked
// by their alpha as the renderer cuts them out (else they export as opaque cards).
TEST(GltfExport, TheRigsTexturesAreEmbeddedAndTheBrowsAndLashesMasked) {
  const exporter::ExportHead head = exporter::load_export_head(kSource / "assets/head/rig", 0);
  ASSERT_EQ(head.textures.size(), 4u) << "skin, brows, lashes, hair: not the eyes, read by the gaze angle";
  const tinygltf::Model m = parse_glb(exporter::gltf_binary(head, sweep(head.geometry, 2, false)));
  ASSERT_EQ(m.images.size(), 3u) << "the hair is hidden unless a scene asks for it";
  for (const tinygltf::Image& image : m.images) {
    EXPECT_EQ(image.mimeType, "image/png");
    EXPECT_GT(image.width, 0) << "tinygltf decodes what it embeds: " << image.name;
  }
  int masked = 0;
  for (const tinygltf::Material& material : m.materials) {
    const bool textured = material.name == "skin" || material.name == "eyebrows" || material.name == "eyelashes";
    EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.index >= 0, textured) << material.name;
    if (textured) {
      EXPECT_EQ(material.pbrMetallicRoughness.baseColorFactor[0], 1.0) << material.name;
    }
    if (material.alphaMode == "MASK") {
      ++masked;
      EXPECT_TRUE(material.name == "eyebrows" || material.name == "eyelashes") << material.name;
    }
  }
  EXPECT_EQ(masked, 2);
}

TEST(GltfExport, AccessorsDescribeTheirData) {
  const exporter::ExportHead head = exporter::load_export_head(kSource / "assets/head/rig", 1);
  const head::HeadGeometry& g = head.geometry;
  scene::Animation anim = sweep(g, 7, true);
  anim.fps = 30.0;
  exporter::GltfStats stats;
  const std::string bytes = exporter::gltf_binary(head, anim, &stats);
  const tinygltf::Model m = parse_glb(bytes);
  EXPECT_EQ(stats.bytes, bytes.size());
  EXPECT_EQ(m.asset.version, "2.0");
  // The skin, the mouth's lining and palate (rigged with it) and the brows and lashes that
  // follow the skin morph; the eyes, teeth and tongue of the default head do not.
  ASSERT_EQ(m.meshes.size(), 2u);
  ASSERT_EQ(m.meshes[0].name, "head");
  const std::vector<std::string> morphing = {"skin", "mouth", "palate", "eyebrows", "eyelashes"};
  ASSERT_EQ(m.meshes[0].primitives.size(), morphing.size());
  for (size_t p = 0; p < morphing.size(); ++p)
    EXPECT_EQ(m.materials.at(static_cast<size_t>(m.meshes[0].primitives[p].material)).name, morphing[p]);
  EXPECT_EQ(m.meshes[1].primitives.size() + morphing.size(), exported_objects(g));
  EXPECT_EQ(stats.primitives, static_cast<int>(exported_objects(g)));
  EXPECT_EQ(m.materials.size(), exported_objects(g));
  const int targets = static_cast<int>(g.target_count());
  ASSERT_EQ(targets, 14);  // PCA1+ .. PCA5-, then the lids and brows: blink_left/right, brow_raise_left/right

  size_t triangles = 0, vertices = 0;
  std::vector<std::string> objects;
  for (size_t mesh = 0; mesh < m.meshes.size(); ++mesh)
  for (const tinygltf::Primitive& prim : m.meshes[mesh].primitives) {
    const std::string object = m.materials.at(static_cast<size_t>(prim.material)).name;
    objects.push_back(object);
    const size_t p = static_cast<size_t>(std::find(g.objects.begin(), g.objects.end(), object) - g.objects.begin());
    ASSERT_LT(p, g.objects.size()) << object;
    const tinygltf::Accessor& pos = m.accessors.at(static_cast<size_t>(prim.attributes.at("POSITION")));
    for (const char* attribute : {"NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"})
      EXPECT_EQ(m.accessors.at(static_cast<size_t>(prim.attributes.at(attribute))).count, pos.count) << attribute;
    const size_t object_triangles = static_cast<size_t>(std::count(g.triangle_object.begin(), g.triangle_object.end(), p));
    EXPECT_EQ(m.accessors.at(static_cast<size_t>(prim.indices)).count, 3 * object_triangles);
    triangles += object_triangles;
    vertices += pos.count;

    // min/max are the data's own bounds, for the base and for every morph target.
    std::vector<int> with_bounds = {prim.attributes.at("POSITION")};
    ASSERT_EQ(prim.targets.size(), mesh == 0 ? static_cast<size_t>(targets) : 0u) << object;
    for (const auto& target : prim.targets) with_bounds.push_back(target.at("POSITION"));
    for (int id : with_bounds) {
      const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(id));
      ASSERT_EQ(a.minValues.size(), 3u);
      ASSERT_EQ(a.maxValues.size(), 3u);
      glm::dvec3 lo(1e30), hi(-1e30);
      for (const glm::vec3& v : vec3s(m, id)) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(a.minValues[static_cast<size_t>(k)], lo[k]);
        EXPECT_EQ(a.maxValues[static_cast<size_t>(k)], hi[k]);
      }
    }
    // The skin: weights sum to 1 over (root, jaw); normals are unit.
    const std::vector<double> w = values(m, prim.attributes.at("WEIGHTS_0"));
    for (size_t v = 0; v < pos.count; ++v) EXPECT_NEAR(w[4 * v] + w[4 * v + 1], 1.0, 1e-6);
    for (const glm::vec3& n : vec3s(m, prim.attributes.at("NORMAL"))) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
  std::sort(objects.begin(), objects.end());
  // One primitive per object but the hidden hair.
  std::vector<std::string> want_objects;
  size_t want_triangles = 0;
  const std::vector<scene::Material> kinds = scene::materials_for(g.objects, scene::HeadSettings{});
  for (size_t o = 0; o < g.objects.size(); ++o)
    if (!kinds[o].hidden) want_objects.push_back(g.objects[o]);
  for (size_t t = 0; t < g.triangle_count(); ++t) want_triangles += !kinds[g.triangle_object[t]].hidden;
  std::sort(want_objects.begin(), want_objects.end());
  EXPECT_EQ(objects, want_objects);
  EXPECT_EQ(triangles, want_triangles);
  // The skin's deltas are stored sparse (the frame comparisons decode them).
  EXPECT_GT(std::count_if(m.accessors.begin(), m.accessors.end(), [](const tinygltf::Accessor& a) { return a.sparse.isSparse; }),
            0);
  EXPECT_EQ(vertices, stats.vertices);
  EXPECT_LE(vertices, g.refined_count());  // refined vertices no triangle uses are left out

  const tinygltf::Value& names = m.meshes[0].extras.Get("targetNames");
  ASSERT_TRUE(names.IsArray());
  ASSERT_EQ(names.ArrayLen(), static_cast<size_t>(targets));
  EXPECT_EQ(names.Get(0).Get<std::string>(), "PCA1+");
  EXPECT_EQ(names.Get(9).Get<std::string>(), "PCA5-");
  EXPECT_EQ(names.Get(10).Get<std::string>(), "blink_left");
  EXPECT_EQ(names.Get(11).Get<std::string>(), "blink_right");
  const tinygltf::Value& reached = m.meshes[0].extras.Get("targetWeights");
  ASSERT_EQ(reached.ArrayLen(), static_cast<size_t>(targets));
  EXPECT_FLOAT_EQ(static_cast<float>(reached.Get(0).GetNumberAsDouble()), g.weight_max[0]);
  EXPECT_FLOAT_EQ(static_cast<float>(reached.Get(9).GetNumberAsDouble()), g.weight_min[4]);

  // The jaw joint sits at the pivot, in metres; the skeleton is (root, jaw, the two eyes).
  ASSERT_EQ(m.skins.size(), 1u);
  ASSERT_EQ(m.skins[0].joints.size(), 4u);
  const tinygltf::Node& jaw = m.nodes.at(static_cast<size_t>(m.skins[0].joints[1]));
  ASSERT_EQ(jaw.translation.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(jaw.translation[static_cast<size_t>(k)], g.jaw_pivot[k] * 0.001, 1e-7);

  // One key per frame at n / fps: the target shares, the jaw's turn about its axis, and
  // each eye's gaze.
  ASSERT_EQ(m.animations.size(), 1u);
  ASSERT_EQ(m.animations[0].channels.size(), 4u);
  const std::vector<double> times = values(m, m.animations[0].samplers[0].input);
  ASSERT_EQ(times.size(), anim.frames.size());
  const glm::vec3 axis = glm::normalize(g.jaw_axis);
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    EXPECT_NEAR(times[n], static_cast<double>(n) / 30.0, 1e-6);
    const int mesh_node = 2, jaw_node = m.skins[0].joints[1];  // node 2: the morphing mesh
    ASSERT_EQ(m.nodes[mesh_node].mesh, 0);
    // The shares by their definition (docs/export-format.md), not by the exporter's own function:
    // w >= 0 drives PCA'q+ by w / reach+, w < 0 drives PCA'q- by w / reach- (both >= 0),
    // the other of the pair stays 0; the lids and brows are not animated here.
    const std::vector<double> shares = key(m, mesh_node, "weights", n);
    ASSERT_EQ(shares.size(), static_cast<size_t>(targets));
    const std::vector<float>& w = anim.frames[n].weights;
    for (size_t q = 0; q < g.weight_max.size(); ++q) {
      const float wq = q < w.size() ? w[q] : 0.0f;
      EXPECT_NEAR(shares[2 * q], wq > 0 ? wq / g.weight_max[q] : 0.0f, 1e-6) << "frame " << n << " PCA" << q + 1 << "+";
      EXPECT_NEAR(shares[2 * q + 1], wq < 0 ? wq / g.weight_min[q] : 0.0f, 1e-6) << "frame " << n << " PCA" << q + 1 << "-";
    }
    for (size_t t = 2 * g.weight_max.size(); t < shares.size(); ++t) EXPECT_EQ(shares[t], 0.0) << "frame " << n;
    const std::vector<double> q = key(m, jaw_node, "rotation", n);
    ASSERT_EQ(q.size(), 4u);
    EXPECT_NEAR(2.0 * std::acos(std::clamp(q[3], -1.0, 1.0)), anim.frames[n].jaw_radians, 1e-5);
    if (anim.frames[n].jaw_radians > 0.01f) {
      EXPECT_NEAR(glm::dot(glm::normalize(glm::vec3(glm::dvec3(q[0], q[1], q[2]))), axis), 1.0f, 1e-5f);
    }
  }
}

// The eyes turn with the gaze: each is a joint at its centre with its vertices bound to it,
// and carries its pupil, iris and sclera in its vertex colours (the renderer's are
// procedural, turned by the gaze in the shader).
TEST(GltfExport, TheEyesFollowTheGazeWithTheirIris) {
  const exporter::ExportHead head = exporter::load_export_head(kSource / "assets/head/rig", 1);
  const head::HeadGeometry& g = head.geometry;
  scene::Animation anim = sweep(g, 3, true);
  anim.frames[1].eyes.gaze_yaw_radians = 0.3f;     // towards the subject's left (+x)
  anim.frames[1].eyes.gaze_pitch_radians = -0.15f;  // down
  const glm::vec3 gaze = scene::gaze_direction(anim.frames[1].eyes);
  const tinygltf::Model m = parse_glb(exporter::gltf_binary(head, anim));
  const std::vector<PrimitiveFrame> rest = gltf_frame(m, 0), turned = gltf_frame(m, 1);
  int eyes = 0;
  for (size_t i = 0; i < rest.size(); ++i) {
    if (scene::material_key(rest[i].object) != "eyes") continue;
    ++eyes;
    const size_t object = static_cast<size_t>(std::find(g.objects.begin(), g.objects.end(), rest[i].object) - g.objects.begin());
    ASSERT_LT(object, g.objects.size());
    const glm::vec3 centre = g.object_centre[object] * static_cast<float>(head.metres_per_unit);
    const std::vector<glm::vec3>& p = rest[i].positions;
    size_t apex = 0;  // the front of the eye: furthest along +z from its centre
    for (size_t v = 0; v < p.size(); ++v)
      if (p[v].z - centre.z > p[apex].z - centre.z) apex = v;
    const glm::vec3 before = p[apex] - centre, after = turned[i].positions[apex] - centre;
    EXPECT_NEAR(glm::length(after), glm::length(before), 1e-6) << rest[i].object << ": turned about its centre";
    EXPECT_NEAR(glm::dot(glm::normalize(after), gaze), glm::normalize(before).z, 1e-5) << rest[i].object;
    EXPECT_GT(after.x, before.x + 0.2f * glm::length(before)) << rest[i].object;
    EXPECT_LT(after.y, before.y - 0.1f * glm::length(before)) << rest[i].object;

    const std::vector<double> colour = values(m, rest[i].primitive->attributes.at("COLOR_0"));
    ASSERT_EQ(colour.size(), 3 * p.size());
    EXPECT_LT(colour[3 * apex], 0.05) << rest[i].object << ": the pupil at the front";
    size_t side = 0;  // a vertex 70 degrees or more from the front: the sclera
    while (side < p.size() && glm::normalize(p[side] - centre).z > 0.34f) ++side;
    ASSERT_LT(side, p.size());
    EXPECT_GT(colour[3 * side], 0.7) << rest[i].object << ": the sclera at the side";
  }
  EXPECT_EQ(eyes, 2);
}

TEST(GltfExport, WithoutAJawTrackTheJawFollowsTheWeights) {
  // The rig's degrees per weight, summed here by hand: the reference frames above use
  // head::jaw_radians_from_weights themselves, so this is what checks that function.
  const exporter::ExportHead head = exporter::load_export_head(kSource / "assets/head/rig", 0);
  const head::HeadGeometry& g = head.geometry;
  ASSERT_EQ(g.jaw_degrees_per_weight.size(), 5u);
  const scene::Animation anim = sweep(g, 5, false);
  const tinygltf::Model m = parse_glb(exporter::gltf_binary(head, anim));
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    double degrees = 0.0;
    for (size_t q = 0; q < 5; ++q) degrees += double{g.jaw_degrees_per_weight[q]} * anim.frames[n].weights[q];
    const std::vector<double> q = key(m, 1, "rotation", n);
    ASSERT_EQ(q.size(), 4u);
    const double sign = glm::dot(glm::dvec3(q[0], q[1], q[2]), glm::dvec3(g.jaw_axis)) < 0.0 ? -1.0 : 1.0;
    EXPECT_NEAR(sign * 2.0 * std::acos(std::clamp(q[3], -1.0, 1.0)) * 180.0 / 3.14159265358979323846, degrees, 1e-3)
        << "frame " << n;
  }
}

TEST(GltfExport, WeightsBeyondTheRigsRangeStayWithinOne) {
  // Blender clamps shape-key values to [0, 1]: a weight three times the rig's range must
  // come out as a morph weight of 1 on a target stored three times as far, and the frame
  // must still be the renderer's.
  const exporter::ExportHead head = exporter::load_export_head(kSource / "assets/head/rig", 0);
  const head::HeadGeometry& g = head.geometry;
  scene::Animation anim = sweep(g, 4, true);
  anim.frames[2].weights[0] = 3.0f * g.weight_max[0];
  anim.frames[3].weights[1] = 2.0f * g.weight_min[1];
  const tinygltf::Model m = parse_glb(exporter::gltf_binary(head, anim));
  double largest = 0.0;
  for (size_t n = 0; n < anim.frames.size(); ++n)
    for (double share : key(m, 2, "weights", n)) largest = std::max(largest, share);
  EXPECT_NEAR(largest, 1.0, 1e-6);
  EXPECT_NEAR(m.meshes[0].extras.Get("targetWeights").Get(0).GetNumberAsDouble(), 3.0 * g.weight_max[0], 1e-4);
  EXPECT_NEAR(m.meshes[0].extras.Get("targetWeights").Get(3).GetNumberAsDouble(), 2.0 * g.weight_min[1], 1e-4);
  EXPECT_NEAR(key(m, 2, "weights", 2)[0], 1.0, 1e-6);
  EXPECT_NEAR(key(m, 2, "weights", 3)[3], 1.0, 1e-6);
  for (size_t n : {size_t{1}, size_t{2}, size_t{3}}) {
    const FrameComparison c = compare_frame(head, anim, n);
    EXPECT_LT(c.max_over_bound, 1e-4 * c.head_size) << "frame " << n;
  }
}

TEST(GltfExport, ARigWithoutShapesExportsWithoutMorphTargets) {
  testing::TempDir dir;
  const fs::path obj = dir.path() / "cube.obj";
  std::ofstream(obj) << "g skin\nv -50 -50 -50\nv 50 -50 -50\nv -50 50 -50\nv 50 50 -50\n"
                        "v -50 -50 50\nv 50 -50 50\nv -50 50 50\nv 50 50 50\n"
                        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\ng eye_left\nf 2 4 8 6\n";
  scene::Animation anim;
  anim.frames.resize(3);
  scene::write_animation_json(dir.path() / "still.json", anim);
  const fs::path out = dir.path() / "cube.glb";
  const exporter::GltfStats stats = exporter::export_gltf(obj, dir.path() / "still.json", out, 2);
  EXPECT_EQ(stats.primitives, 2);
  EXPECT_EQ(stats.targets, 0);
  EXPECT_EQ(stats.triangles, 6u * 16u * 2u);  // 6 quads, 16 each at level 2, 2 triangles a quad
  EXPECT_EQ(fs::file_size(out), stats.bytes);
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, out.string())) << err;
  EXPECT_TRUE(m.meshes[0].primitives[0].targets.empty());
  // No morph weights to animate: only the jaw and the group named like an eye turn.
  ASSERT_EQ(m.animations[0].channels.size(), 2u);
  EXPECT_EQ(m.animations[0].channels[0].target_path, "rotation");
  EXPECT_EQ(m.animations[0].channels[1].target_path, "rotation");
  EXPECT_EQ(m.nodes.at(static_cast<size_t>(m.animations[0].channels[1].target_node)).name, "eye_left");
  const tinygltf::Accessor& pos = m.accessors.at(static_cast<size_t>(m.meshes[0].primitives[0].attributes.at("POSITION")));
  EXPECT_LE(pos.maxValues[0], 0.05 + 1e-7);  // mm -> m: the cube's half width is 50 mm
  EXPECT_GT(pos.maxValues[0], 0.03);
}

TEST(GltfExport, BadInputIsReportedWithTheFileAndNothingIsWritten) {
  testing::TempDir dir;
  const fs::path rig = kSource / "assets/head/rig";
  scene::Animation anim;
  anim.components = 7;
  scene::FaceState rest;
  rest.weights.assign(7, 0.0f);
  anim.frames.assign(2, rest);
  scene::write_animation_json(dir.path() / "seven.json", anim);
  const fs::path out = dir.path() / "head.glb";

  std::string e = testing::error_message([&] { exporter::export_gltf(dir.path() / "no-rig", dir.path() / "seven.json", out, 0); });
  EXPECT_NE(e.find("no-rig: no such rig"), std::string::npos) << e;
  fs::create_directory(dir.path() / "empty-rig");
  e = testing::error_message([&] { exporter::export_gltf(dir.path() / "empty-rig", dir.path() / "seven.json", out, 0); });
  EXPECT_NE(e.find("empty-rig/rig.json: no such rig"), std::string::npos) << e;
  e = testing::error_message([&] { exporter::export_gltf(rig, dir.path() / "seven.json", out, 0); });
  EXPECT_NE(e.find("seven.json: 7 components, but the rig"), std::string::npos) << e;
  EXPECT_NE(e.find("has 5"), std::string::npos) << e;
  e = testing::error_message([&] { exporter::export_gltf(rig, dir.path() / "missing.json", out, 0); });
  EXPECT_NE(e.find("missing.json"), std::string::npos) << e;
  e = testing::error_message([&] { exporter::export_gltf(rig, dir.path() / "seven.json", dir.path() / "head.gltf", 0); });
  EXPECT_NE(e.find("head.gltf: expected a .glb"), std::string::npos) << e;
  anim.components = 5;
  anim.frames.clear();
  scene::write_animation_json(dir.path() / "empty.json", anim);
  e = testing::error_message([&] { exporter::export_gltf(rig, dir.path() / "empty.json", out, 0); });
  EXPECT_NE(e.find("empty.json: the animation has no frames"), std::string::npos) << e;
  e = testing::error_message([] { exporter::metres_per_unit("inch"); });
  EXPECT_NE(e.find("unknown units \"inch\""), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_TRUE(entry.path().extension() == ".json" || entry.is_directory()) << entry.path();
}

}  // namespace speechface
