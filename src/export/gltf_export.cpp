#include "export/gltf_export.h"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "core/object_kind.h"
#include "core/version.h"
#include "head/head_loader.h"
#include "head/rig_file.h"
#include "scene/materials.h"

namespace speechface::exporter {

namespace fs = std::filesystem;

namespace {

// Everything goes into buffer 0, which a .glb stores as its BIN chunk.
class BinaryBuilder {
 public:
  explicit BinaryBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  // A buffer view over a copy of `bytes`, 4-byte aligned (every component type we use
  // is at most 4 bytes wide). target 0: none (animation data, sparse parts, matrices).
  int view(const void* bytes, size_t size, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data.size();
    v.byteLength = size;
    v.target = target;
    const auto* b = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), b, b + size);
    model_.bufferViews.push_back(v);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }
  template <class T>
  int view(const std::vector<T>& values, int target) {
    return view(values.data(), values.size() * sizeof(T), target);
  }

  int accessor(int buffer_view, int component_type, int type, size_t count) {
    tinygltf::Accessor a;
    a.bufferView = buffer_view;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  // A VEC3 float accessor with min/max (POSITION needs them, morph targets included).
  // Morph-target deltas are mostly zero (a shape moves the face, not the skull): stored
  // sparse when that is smaller.
  int vec3(const std::vector<glm::vec3>& values, bool is_delta) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    std::vector<uint32_t> nonzero;
    for (size_t i = 0; i < values.size(); ++i) {
      lo = glm::min(lo, values[i]);
      hi = glm::max(hi, values[i]);
      if (values[i] != glm::vec3(0.0f)) nonzero.push_back(static_cast<uint32_t>(i));
    }
    int id = 0;
    if (!is_delta) {
      id = accessor(view(values, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                    values.size());
    } else if (nonzero.size() * (sizeof(uint32_t) + sizeof(glm::vec3)) < values.size() * sizeof(glm::vec3)) {
      // All zeros (the lids' shapes on the mouth's lining) would need no data at all, but
      // assimp refuses an accessor without any: one explicit zero keeps it readable.
      if (nonzero.empty()) nonzero.push_back(0);
      std::vector<glm::vec3> moved;
      for (uint32_t i : nonzero) moved.push_back(values[i]);
      id = accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, values.size());
      tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(id)];
      a.sparse.isSparse = true;
      a.sparse.count = static_cast<int>(nonzero.size());
      a.sparse.indices.bufferView = view(nonzero, 0);
      a.sparse.indices.byteOffset = 0;  // tinygltf leaves the sparse fields uninitialised
      a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      a.sparse.values.bufferView = view(moved, 0);
      a.sparse.values.byteOffset = 0;
    } else {
      id = accessor(view(values, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                    values.size());
    }
    tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(id)];
    a.minValues = {lo.x, lo.y, lo.z};
    a.maxValues = {hi.x, hi.y, hi.z};
    return id;
  }

 private:
  tinygltf::Model& model_;
};

// Refined value r = sum of stencil weights * control values (what the GPU stencil pass does).
template <class T>
std::vector<T> refine(const head::HeadGeometry& head, const std::vector<T>& control) {
  std::vector<T> out(head.refined_count(), T(0.0f));
  for (size_t r = 0; r < out.size(); ++r)
    for (uint32_t k = head.stencil_offsets[r]; k < head.stencil_offsets[r + 1]; ++k)
      out[r] += head.stencil_weights[k] * control[head.stencil_indices[k]];
  return out;
}

// Area-weighted vertex normals, like the renderer's normal pass.
std::vector<glm::vec3> vertex_normals(const head::HeadGeometry& head, const std::vector<glm::vec3>& p) {
  std::vector<glm::vec3> n(p.size(), glm::vec3(0.0f));
  for (size_t t = 0; t < head.triangle_count(); ++t) {
    const uint32_t a = head.triangles[3 * t], b = head.triangles[3 * t + 1], c = head.triangles[3 * t + 2];
    const glm::vec3 face = glm::cross(p[b] - p[a], p[c] - p[a]);
    n[a] += face, n[b] += face, n[c] += face;
  }
  for (glm::vec3& v : n) {
    const float len = glm::length(v);
    // glTF requires unit normals; a vertex whose triangles have no area gets +z (the
    // renderer's zero would not validate).
    v = len > 0.0f ? v / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
  return n;
}

// Control-cage delta of target t (PCA'q+ at t = 2q, PCA'q- at t = 2q + 1), dense.
std::vector<glm::vec3> control_delta(const head::HeadGeometry& head, int target) {
  std::vector<glm::vec3> d(head.base.size(), glm::vec3(0.0f));
  for (size_t v = 0; v < head.base.size(); ++v)
    for (uint32_t i = head.delta_offsets[v]; i < head.delta_offsets[v + 1]; ++i)
      if (static_cast<int>(head.deltas[i].w) == target) d[v] += glm::vec3(head.deltas[i]);
  return d;
}

// PCA1+, PCA1-, ... then the rig's named shapes (blink_left, blink_right).
std::string target_name(const head::HeadGeometry& head, int t) {
  if (t >= 2 * head.components) return head.shape_names[static_cast<size_t>(t - 2 * head.components)];
  return "PCA" + std::to_string(t / 2 + 1) + (t % 2 == 0 ? "+" : "-");
}

// A frame's share of every target: the PCA shapes from its weights, the named shapes from
// its channels (the lids from the blink channels).
std::vector<float> frame_shares(const head::HeadGeometry& head, const scene::FaceState& f) {
  std::vector<float> shape_shares;
  for (const std::string& name : head.shape_names) shape_shares.push_back(scene::shape_share(f, name));
  return head::target_shares(head, f.weights, shape_shares);
}

// Per target, the largest share the animation asks for, at least 1. Blender (shape-key
// sliders) and other tools clamp morph weights to [0, 1], so a target is stored at this
// share and its weights divided by it: a weight beyond the rig's range still plays.
std::vector<float> target_reach(const head::HeadGeometry& head, const scene::Animation& anim) {
  std::vector<float> reach(head.target_count(), 1.0f);
  for (const scene::FaceState& f : anim.frames) {
    const std::vector<float> shares = frame_shares(head, f);
    for (size_t t = 0; t < reach.size(); ++t) reach[t] = std::max(reach[t], shares[t]);
  }
  return reach;
}

// The renderer's procedural eye (shaders/shading.glsl, eye_albedo) at rest gaze (+z), for a
// point `from_centre` of the eye: pupil, iris darkening to its limbal ring, sclera. The iris
// fibres, finer than an eye's vertices, are left as their mean (0.75).
glm::vec3 eye_colour(const scene::Material& m, const glm::vec3& from_centre) {
  const float length = glm::length(from_centre);
  const float angle = std::acos(std::clamp(length > 0.0f ? from_centre.z / length : 1.0f, -1.0f, 1.0f));
  const float iris = glm::radians(m.iris_degrees);
  if (angle < 0.42f * iris) return glm::vec3(0.012f);
  if (angle < iris) {
    const float t = std::clamp((angle - 0.8f * iris) / (0.2f * iris), 0.0f, 1.0f);
    return m.iris_colour * 0.75f * (1.0f - 0.7f * t * t * (3.0f - 2.0f * t));
  }
  return {0.82f, 0.78f, 0.74f};
}

tinygltf::Material material(const std::string& name, const scene::Material& m) {
  tinygltf::Material out;
  out.name = name;
  // An eye's colours are its vertices' (COLOR_0), which glTF multiplies by the base colour.
  const glm::vec3 base = m.eye ? glm::vec3(1.0f) : m.base_colour;
  out.pbrMetallicRoughness.baseColorFactor = {base.r, base.g, base.b, 1.0};
  out.pbrMetallicRoughness.metallicFactor = 0.0;
  out.pbrMetallicRoughness.roughnessFactor = m.roughness;
  return out;
}

// `image` (PNG or JPEG) embedded in the binary buffer as `m`'s base-colour texture; a cut-out
// card's (hair) alpha masks it at one half, as the renderer's coverage does, seen from both sides.
void add_base_colour_texture(tinygltf::Model& model, BinaryBuilder& bin, tinygltf::Material& m, const fs::path& image,
                             bool cut_out) {
  const std::string bytes = read_file(image, "the texture", kMaxImageFileBytes);
  tinygltf::Image img;
  img.name = image.stem().string();
  img.bufferView = bin.view(bytes.data(), bytes.size(), 0);
  img.mimeType = lower_extension(image) == ".png" ? "image/png" : "image/jpeg";
  if (model.samplers.empty()) {
    tinygltf::Sampler s;
    s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    model.samplers.push_back(s);
  }
  tinygltf::Texture tex;
  tex.sampler = 0;
  tex.source = static_cast<int>(model.images.size());
  model.images.push_back(std::move(img));
  m.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model.textures.size());
  model.textures.push_back(tex);
  if (cut_out) {
    m.alphaMode = "MASK";
    m.alphaCutoff = 0.5;
    m.doubleSided = true;
  }
}

// The refined surface at rest and at every target's reach (target_reach), in metres, and the
// refined jaw weights: what each object's primitive takes its slice of.
struct RefinedHead {
  std::vector<glm::vec3> rest, rest_normals;
  std::vector<std::vector<glm::vec3>> position_delta, normal_delta;  // per target
  std::vector<float> jaw_weight;
};

RefinedHead refine_head(const head::HeadGeometry& head, float scale, const std::vector<float>& reach) {
  RefinedHead out;
  out.rest = refine(head, head.base);
  for (glm::vec3& p : out.rest) p *= scale;
  out.rest_normals = vertex_normals(head, out.rest);
  for (int t = 0; t < static_cast<int>(head.target_count()); ++t) {
    std::vector<glm::vec3> d = refine(head, control_delta(head, t));
    for (glm::vec3& v : d) v *= scale * reach[static_cast<size_t>(t)];
    std::vector<glm::vec3> moved = out.rest;
    for (size_t r = 0; r < moved.size(); ++r) moved[r] += d[r];
    std::vector<glm::vec3> n = vertex_normals(head, moved);
    for (size_t r = 0; r < n.size(); ++r) n[r] -= out.rest_normals[r];
    out.position_delta.push_back(std::move(d));
    out.normal_delta.push_back(std::move(n));
  }
  // Refined like positions, so a refined vertex between the chin and the cheek turns
  // partly with the jaw.
  out.jaw_weight = refine(head, head.jaw_weight);
  return out;
}

// An eye: its object, its joint (index into the skin's joints) and its centre in metres (the
// centre of its control vertices, where the renderer turns its iris from).
struct EyeJoint {
  uint32_t object;
  uint8_t joint;
  glm::vec3 centre;
};

// One object's triangles as a primitive over its own vertices (ascending refined order,
// renumbered from 0), with morph targets when any shape moves it. Empty: no triangles.
// An eye (`eye` set) is bound wholly to its joint and coloured from its material's iris.
std::optional<tinygltf::Primitive> object_primitive(BinaryBuilder& bin, const head::HeadGeometry& head,
                                                    const RefinedHead& refined, uint32_t object,
                                                    const EyeJoint* eye, const scene::Material& object_material) {
  std::vector<bool> used(head.refined_count(), false);
  for (size_t t = 0; t < head.triangle_count(); ++t)
    if (head.triangle_object[t] == object)
      for (size_t k = 0; k < 3; ++k) used[head.triangles[3 * t + k]] = true;
  std::vector<uint32_t> local(head.refined_count(), 0), global, indices;
  for (uint32_t r = 0; r < used.size(); ++r)
    if (used[r]) local[r] = static_cast<uint32_t>(global.size()), global.push_back(r);
  if (global.empty()) return std::nullopt;
  for (size_t t = 0; t < head.triangle_count(); ++t)
    if (head.triangle_object[t] == object)
      for (size_t k = 0; k < 3; ++k) indices.push_back(local[head.triangles[3 * t + k]]);

  auto slice = [&](const std::vector<glm::vec3>& all) {
    std::vector<glm::vec3> out;
    for (uint32_t r : global) out.push_back(all[r]);
    return out;
  };
  std::vector<glm::vec2> uv;
  std::vector<uint8_t> joints;
  std::vector<float> weights;
  for (uint32_t r : global) {
    uv.emplace_back(head.uvs[r].x, 1.0f - head.uvs[r].y);  // OBJ's v points up, glTF's down
    if (eye) {
      joints.insert(joints.end(), {eye->joint, 0, 0, 0});
      weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
      continue;
    }
    const float w = std::clamp(refined.jaw_weight[r], 0.0f, 1.0f);
    // (head_root, jaw); a zero weight names joint 0, as the glTF validator wants.
    joints.insert(joints.end(), {0, static_cast<uint8_t>(w > 0.0f ? 1 : 0), 0, 0});
    weights.insert(weights.end(), {1.0f - w, w, 0.0f, 0.0f});
  }

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = bin.vec3(slice(refined.rest), false);
  prim.attributes["NORMAL"] = bin.vec3(slice(refined.rest_normals), false);
  prim.attributes["TEXCOORD_0"] = bin.accessor(bin.view(uv, TINYGLTF_TARGET_ARRAY_BUFFER),
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, uv.size());
  prim.attributes["JOINTS_0"] = bin.accessor(bin.view(joints, TINYGLTF_TARGET_ARRAY_BUFFER),
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, global.size());
  prim.attributes["WEIGHTS_0"] = bin.accessor(bin.view(weights, TINYGLTF_TARGET_ARRAY_BUFFER),
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, global.size());
  prim.indices = bin.accessor(bin.view(indices, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
  if (eye) {
    std::vector<glm::vec3> colours;
    for (uint32_t r : global) colours.push_back(eye_colour(object_material, refined.rest[r] - eye->centre));
    prim.attributes["COLOR_0"] = bin.accessor(bin.view(colours, TINYGLTF_TARGET_ARRAY_BUFFER),
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, colours.size());
  }
  bool morphs = false;
  for (size_t t = 0; t < refined.position_delta.size(); ++t)
    for (uint32_t r : global)
      morphs = morphs || refined.position_delta[t][r] != glm::vec3(0.0f) || refined.normal_delta[t][r] != glm::vec3(0.0f);
  if (morphs)
    for (size_t t = 0; t < refined.position_delta.size(); ++t)
      prim.targets.push_back({{"POSITION", bin.vec3(slice(refined.position_delta[t]), true)},
                              {"NORMAL", bin.vec3(slice(refined.normal_delta[t]), true)}});
  return prim;
}

// Node 0 the head's root at the origin, node 1 the jaw at the pivot (its child).
void add_skeleton(tinygltf::Model& model, const glm::vec3& pivot) {
  tinygltf::Node root, jaw;
  root.name = "head_root";
  root.children = {1};
  jaw.name = "jaw";
  jaw.translation = {pivot.x, pivot.y, pivot.z};
  model.nodes = {root, jaw};
}

// The eyes' nodes (children of the root, at their centres, after the meshes' nodes so that
// rigs without eyes keep their layout) and the skin: joints (head_root, jaw, eyes...), each
// bound at its node's rest place. Returns the eyes' node indices.
std::vector<int> add_eyes_and_skin(tinygltf::Model& model, BinaryBuilder& bin, const head::HeadGeometry& head,
                                   const glm::vec3& pivot, const std::vector<EyeJoint>& eyes) {
  tinygltf::Skin skin;
  skin.name = "head_skin";
  skin.joints = {0, 1};
  skin.skeleton = 0;
  std::vector<glm::vec3> places = {glm::vec3(0.0f), pivot};
  std::vector<int> nodes;
  for (const EyeJoint& e : eyes) {
    tinygltf::Node node;
    node.name = head.objects[e.object];
    node.translation = {e.centre.x, e.centre.y, e.centre.z};
    nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes[0].children.push_back(nodes.back());
    skin.joints.push_back(nodes.back());
    places.push_back(e.centre);
    model.nodes.push_back(node);
  }
  std::vector<float> inverse_bind;  // column-major 4x4 per joint: translate(-place)
  for (const glm::vec3& p : places)
    inverse_bind.insert(inverse_bind.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x, -p.y, -p.z, 1});
  skin.inverseBindMatrices =
      bin.accessor(bin.view(inverse_bind, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, places.size());
  model.skins.push_back(skin);
  return nodes;
}

// One key per ANIM frame at n / fps, LINEAR like Animation::at_time between frames: the
// target shares on the morphing node (if any), the jaw's turn on node 1, and each eye node
// turned from straight ahead (+z) to the frame's gaze: yaw about +y after pitch about -x,
// which takes +z to scene::gaze_direction.
void add_animation(tinygltf::Model& model, BinaryBuilder& bin, const head::HeadGeometry& head,
                   const scene::Animation& anim, const std::vector<float>& reach, int morphing_node,
                   const std::vector<int>& eye_nodes) {
  const glm::vec3 axis = glm::normalize(head.jaw_axis);
  std::vector<float> times, shares, rotations, gazes;
  for (size_t n = 0; n < anim.frames.size(); ++n) {
    const scene::FaceState& f = anim.frames[n];
    times.push_back(static_cast<float>(static_cast<double>(n) / anim.fps));
    const std::vector<float> share = frame_shares(head, f);
    for (size_t t = 0; t < share.size(); ++t) shares.push_back(share[t] / reach[t]);
    const float angle = anim.has_jaw ? f.jaw_radians : head::jaw_radians_from_weights(head, f.weights);
    const glm::quat q = glm::angleAxis(angle, axis);
    rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    const glm::quat gaze = glm::angleAxis(f.eyes.gaze_yaw_radians, glm::vec3(0, 1, 0)) *
                           glm::angleAxis(-f.eyes.gaze_pitch_radians, glm::vec3(1, 0, 0));
    gazes.insert(gazes.end(), {gaze.x, gaze.y, gaze.z, gaze.w});
  }
  const int input = bin.accessor(bin.view(times, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, times.size());
  model.accessors[static_cast<size_t>(input)].minValues = {times.front()};
  model.accessors[static_cast<size_t>(input)].maxValues = {times.back()};
  tinygltf::Animation animation;
  animation.name = "speech";
  auto channel = [&](int node, const char* path, const std::vector<float>& values, int type, size_t count) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = bin.accessor(bin.view(values, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, type, count);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(animation.samplers.size() - 1);
    c.target_node = node;
    c.target_path = path;
    animation.channels.push_back(c);
  };
  if (morphing_node >= 0) channel(morphing_node, "weights", shares, TINYGLTF_TYPE_SCALAR, shares.size());
  channel(1, "rotation", rotations, TINYGLTF_TYPE_VEC4, times.size());
  for (int eye : eye_nodes) channel(eye, "rotation", gazes, TINYGLTF_TYPE_VEC4, times.size());
  model.animations.push_back(std::move(animation));
}

}  // namespace

double metres_per_unit(const std::string& units) {
  if (units == "mm") return 0.001;
  if (units == "cm") return 0.01;
  if (units == "dm") return 0.1;
  if (units == "m") return 1.0;
  throw Error("unknown units \"" + units + "\" (expected mm, cm, dm or m)");
}

ExportHead load_export_head(const fs::path& rig_path, int level) {
  const fs::path path = fs::is_directory(rig_path) ? rig_path / "rig.json" : rig_path;
  if (!fs::exists(path)) fail_in_file(path, "no such rig (expected a rig folder, its rig.json, or an OBJ mesh)");
  ExportHead head;
  if (path.extension() != ".json") {
    head.geometry = head::load_head(path, level);  // an OBJ, in mm like every cage
    return head;
  }
  const head::Rig rig = head::read_rig(path);
  try {
    head.metres_per_unit = metres_per_unit(rig.units);
    head.geometry = head::head_from_rig(rig, level);
  } catch (const Error& e) {
    fail_in_file(path, e.what());
  }
  for (const auto& [group, file] : rig.textures) {
    // An eye's texture is read by the gaze angle, not the UVs (docs/rig-format.md): glTF has
    // no such lookup, so the eyes export in their colour.
    if (object_kind(group) == "eyes") continue;
    const std::string ext = lower_extension(file);
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") {
      std::fprintf(stderr, "%s: the texture %s is neither PNG nor JPEG, which glTF embeds; %s is exported untextured\n",
                   path.c_str(), file.c_str(), group.c_str());
      continue;
    }
    head.textures[group] = path.parent_path() / file;
  }
  return head;
}

std::string gltf_binary(const ExportHead& export_head, const scene::Animation& anim, GltfStats* stats) {
  const head::HeadGeometry& head = export_head.geometry;
  head.validate();
  if (anim.frames.empty()) throw Error("the animation has no frames");
  if (anim.components > head.components)
    throw Error("the animation has " + std::to_string(anim.components) + " components, the rig " +
                std::to_string(head.components));
  const float scale = static_cast<float>(export_head.metres_per_unit);
  const int targets = static_cast<int>(head.target_count());
  const std::vector<float> reach = target_reach(head, anim);
  const RefinedHead refined = refine_head(head, scale, reach);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("speechface ") + kVersion;
  BinaryBuilder bin(model);
  add_skeleton(model, head.jaw_pivot * scale);

  // glTF gives every primitive of a mesh the same morph targets, so the objects no shape
  // moves (eyes, teeth, palate ... in our rigs) go to a second mesh without any.
  tinygltf::Mesh morphing, rigid;
  morphing.name = "head";
  rigid.name = "head_rigid";
  // A textured object's colour is its texture's, as the renderer has it.
  std::vector<std::string> textured;
  for (const auto& [object, file] : export_head.textures) textured.push_back(object);
  const std::vector<scene::Material> materials =
      scene::materials_for(head.objects, scene::HeadSettings{}, scene::textured_object_colours(textured));
  std::vector<EyeJoint> eyes;  // joints 2, 3 ... of the skin
  for (uint32_t object = 0; object < head.objects.size(); ++object)
    if (materials[object].eye)
      eyes.push_back({object, static_cast<uint8_t>(2 + eyes.size()), head.object_centre[object] * scale});
  GltfStats s;
  for (uint32_t object = 0; object < head.objects.size(); ++object) {
    if (materials[object].hidden) continue;  // the hair, which scenes show only when asked
    auto eye = std::find_if(eyes.begin(), eyes.end(), [&](const EyeJoint& e) { return e.object == object; });
    std::optional<tinygltf::Primitive> prim =
        object_primitive(bin, head, refined, object, eye == eyes.end() ? nullptr : &*eye, materials[object]);
    if (!prim) continue;
    prim->material = static_cast<int>(model.materials.size());
    model.materials.push_back(material(head.objects[object], materials[object]));
    if (const auto t = export_head.textures.find(head.objects[object]); t != export_head.textures.end())
      add_base_colour_texture(model, bin, model.materials.back(), t->second, scene::material_key(head.objects[object]) == "hair");
    ++s.primitives;
    s.vertices += model.accessors[static_cast<size_t>(prim->attributes.at("POSITION"))].count;
    s.triangles += model.accessors[static_cast<size_t>(prim->indices)].count / 3;
    (prim->targets.empty() ? rigid : morphing).primitives.push_back(std::move(*prim));
  }
  if (!morphing.primitives.empty()) {
    // targetWeights: the PCA weight (or a named shape's share) each target shows at morph weight 1.
    tinygltf::Value::Array names, weights;
    for (int t = 0; t < targets; ++t) {
      const size_t q = static_cast<size_t>(t / 2);
      const float at_one = t >= 2 * head.components ? 1.0f : t % 2 == 0 ? head.weight_max[q] : head.weight_min[q];
      names.emplace_back(target_name(head, t));
      weights.emplace_back(static_cast<double>(at_one * reach[static_cast<size_t>(t)]));
    }
    morphing.weights.assign(static_cast<size_t>(targets), 0.0);
    morphing.extras = tinygltf::Value(
        tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}, {"targetWeights", tinygltf::Value(weights)}});
  }

  // One skinned node per mesh, at the scene root (glTF ignores a skinned node's own transform).
  tinygltf::Scene scene;
  scene.name = "speechface";
  scene.nodes = {0};
  int morphing_node = -1;
  for (tinygltf::Mesh* mesh : {&morphing, &rigid}) {
    if (mesh->primitives.empty()) continue;
    tinygltf::Node node;
    node.name = mesh->name;
    node.mesh = static_cast<int>(model.meshes.size());
    node.skin = 0;
    if (mesh == &morphing) morphing_node = static_cast<int>(model.nodes.size());
    scene.nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(node);
    model.meshes.push_back(std::move(*mesh));
  }
  const std::vector<int> eye_nodes = add_eyes_and_skin(model, bin, head, head.jaw_pivot * scale, eyes);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  add_animation(model, bin, head, anim, reach, morphing_node, eye_nodes);
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);

  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, glb, false, true)) throw Error("tinygltf could not serialise the model");
  std::string bytes = glb.str();
  s.bytes = bytes.size();
  s.targets = morphing_node >= 0 ? targets : 0;
  s.frames = static_cast<int>(anim.frames.size());
  if (stats) *stats = s;
  return bytes;
}

GltfStats export_gltf(const fs::path& rig, const fs::path& anim_path, const fs::path& out, int level) {
  if (out.extension() != ".glb") fail_in_file(out, "expected a .glb output (binary glTF)");
  const ExportHead head = load_export_head(rig, level);
  const scene::Animation anim = scene::read_animation(anim_path);
  if (anim.frames.empty()) fail_in_file(anim_path, "the animation has no frames");
  if (anim.components > head.geometry.components)
    fail_in_file(anim_path, std::to_string(anim.components) + " components, but the rig " + rig.string() + " has " +
                                std::to_string(head.geometry.components));
  GltfStats stats;
  const std::string bytes = gltf_binary(head, anim, &stats);
  write_file_atomic(out, bytes);
  return stats;
}

}  // namespace speechface::exporter
