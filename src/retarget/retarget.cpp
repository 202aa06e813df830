#include "retarget/retarget.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <set>
#include <sstream>

#include "character/character.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file.h"
#include "core/shape_names.h"

namespace speechface::retarget {
namespace fs = std::filesystem;

namespace {

// The user's glTF as it is: images stay the bytes they were (never decoded and re-encoded).
bool keep_image_bytes(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// A rig in assimp's hands leaves as a glb2 blob (assimp's exporter), which drops the target
// names: they are put back from assimp's own anim meshes, mesh by mesh (the exporter keeps
// the meshes' order and names).
tinygltf::Model through_assimp(const fs::path& rig) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(rig.string(), aiProcess_Triangulate);
  if (!scene || !scene->mRootNode) fail_in_file(rig, std::string("cannot read the rig: ") + importer.GetErrorString());
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene, "glb2");
  if (!blob) fail_in_file(rig, std::string("assimp cannot convert the rig to glTF: ") + exporter.GetErrorString());
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn, static_cast<const unsigned char*>(blob->data),
                                   static_cast<unsigned int>(blob->size)))
    fail_in_file(rig, "assimp's glTF of the rig does not read back: " + err);
  if (model.meshes.size() != scene->mNumMeshes) fail_in_file(rig, "assimp's glTF of the rig has other meshes than the rig");
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (mesh->mNumAnimMeshes == 0) continue;
    tinygltf::Value::Array names;
    for (unsigned a = 0; a < mesh->mNumAnimMeshes; ++a) {
      names.emplace_back(character::anim_mesh_shape_name(mesh->mAnimMeshes[a]->mName.C_Str()));
    }
    for (tinygltf::Primitive& p : model.meshes[m].primitives)
      if (p.targets.size() != names.size()) fail_in_file(rig, "assimp's glTF of mesh " + std::string(mesh->mName.C_Str()) + " lost morph targets");
    tinygltf::Value::Object extras = model.meshes[m].extras.IsObject() ? model.meshes[m].extras.Get<tinygltf::Value::Object>()
                                                                       : tinygltf::Value::Object{};
    extras["targetNames"] = tinygltf::Value(names);
    model.meshes[m].extras = tinygltf::Value(extras);
  }
  return model;
}

tinygltf::Model load_rig(const fs::path& rig) {
  require_regular_file(rig, "the rig", kMaxImageFileBytes);
  const std::string ext = lower_extension(rig);
  if (ext != ".glb" && ext != ".gltf") return through_assimp(rig);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  std::string err, warn;
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, rig.string())
                                : loader.LoadASCIIFromFile(&model, &err, &warn, rig.string());
  if (!ok) fail_in_file(rig, "not a readable glTF: " + (err.empty() ? std::string("unknown error") : err));
  if (model.buffers.size() > 1)
    fail_in_file(rig, std::to_string(model.buffers.size()) + " buffers: pack the rig into one .glb first (one buffer)");
  return model;
}

std::vector<std::string> target_names(const tinygltf::Mesh& mesh) {
  std::vector<std::string> names;
  if (mesh.extras.IsObject() && mesh.extras.Has("targetNames")) {
    const tinygltf::Value& v = mesh.extras.Get("targetNames");
    for (size_t i = 0; v.IsArray() && i < v.ArrayLen(); ++i)
      names.push_back(v.Get(static_cast<int>(i)).IsString() ? v.Get(static_cast<int>(i)).Get<std::string>() : "");
  }
  return names;
}

size_t target_count(const tinygltf::Mesh& mesh) {
  size_t n = 0;
  for (const tinygltf::Primitive& p : mesh.primitives) n = std::max(n, p.targets.size());
  return n;
}

std::vector<RigTargets> targets_of(const tinygltf::Model& model, const fs::path& rig) {
  std::vector<RigTargets> out;
  for (const tinygltf::Mesh& mesh : model.meshes) {
    const size_t n = target_count(mesh);
    if (n == 0) continue;
    std::vector<std::string> names = target_names(mesh);
    if (names.size() != n)
      fail_in_file(rig, "mesh \"" + mesh.name + "\" has " + std::to_string(n) + " morph targets but " +
                            std::to_string(names.size()) + " names (mesh.extras.targetNames): they cannot be matched");
    out.push_back({mesh.name, std::move(names)});
  }
  return out;
}

// The track's value for a canonical name, or -1 when the track has no such shape.
float track_value(const arkit::ArkitFrame& f, const std::string& canonical) {
  const auto& a = arkit_shape_names();
  if (const auto it = std::find(a.begin(), a.end(), canonical); it != a.end()) return f.arkit[static_cast<size_t>(it - a.begin())];
  const auto& v = oculus_viseme_names();
  if (const auto it = std::find(v.begin(), v.end(), canonical); it != v.end()) return f.visemes[static_cast<size_t>(it - v.begin())];
  return -1.0f;
}

// Appends float data to buffer 0 as a view (no target: animation data) and an accessor.
int float_accessor(tinygltf::Model& model, const std::vector<float>& values, int type, size_t count) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  data.insert(data.end(), bytes, bytes + view.byteLength);
  model.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(model.bufferViews.size() - 1);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = count;
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

// A rig's jaw bone (the rule the renderer reads a character's jaw by: the shallowest node
// named like a jaw, character::names_a_jaw_bone, that is a skin's joint or has one under
// it), or -1; and the world rotation of its parent in the rest pose.
struct JawJoint {
  int node = -1;
  glm::quat parent_world{1.0f, 0.0f, 0.0f, 0.0f};
};
glm::quat rest_rotation(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat3 m;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m[c][r] = static_cast<float>(n.matrix[static_cast<size_t>(4 * c + r)]);
    for (int c = 0; c < 3; ++c) m[c] = glm::normalize(m[c]);  // without its scale
    return glm::quat_cast(m);
  }
  if (n.rotation.size() == 4)
    return glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]), static_cast<float>(n.rotation[1]),
                     static_cast<float>(n.rotation[2]));
  return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
}
JawJoint jaw_joint(const tinygltf::Model& model) {
  const size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (size_t p = 0; p < n; ++p)
    for (int c : model.nodes[p].children)
      if (c >= 0 && static_cast<size_t>(c) < n) parent[static_cast<size_t>(c)] = static_cast<int>(p);
  std::vector<char> joint(n, 0);
  for (const tinygltf::Skin& s : model.skins)
    for (int j : s.joints)
      if (j >= 0 && static_cast<size_t>(j) < n) joint[static_cast<size_t>(j)] = 1;
  // A joint makes every node above it one that deforms through it.
  std::vector<char> deforms = joint;
  for (size_t j = 0; j < n; ++j)
    if (joint[j])
      for (int p = parent[j], steps = 0; p >= 0 && steps < static_cast<int>(n); p = parent[static_cast<size_t>(p)], ++steps)
        deforms[static_cast<size_t>(p)] = 1;
  JawJoint out;
  int best_depth = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!deforms[k] || !character::names_a_jaw_bone(model.nodes[k].name)) continue;
    int depth = 0;
    for (int p = parent[k]; p >= 0 && depth <= static_cast<int>(n); p = parent[static_cast<size_t>(p)]) ++depth;
    if (out.node < 0 || depth < best_depth) out.node = static_cast<int>(k), best_depth = depth;
  }
  if (out.node < 0) return out;
  for (int p = parent[static_cast<size_t>(out.node)], steps = 0; p >= 0 && steps < static_cast<int>(n);
       p = parent[static_cast<size_t>(p)], ++steps)
    out.parent_world = rest_rotation(model.nodes[static_cast<size_t>(p)]) * out.parent_world;
  return out;
}

}  // namespace

std::vector<RigTargets> rig_targets(const fs::path& rig) { return targets_of(load_rig(rig), rig); }

std::string retarget_glb(const fs::path& rig, const arkit::ArkitTrack& track,
                         const std::map<std::string, std::string>& names, RetargetReport* report) {
  if (track.frames.empty()) throw Error("the ARKit track has no frames");
  tinygltf::Model model = load_rig(rig);
  const std::vector<RigTargets> rig_shapes = targets_of(model, rig);
  if (rig_shapes.empty()) fail_in_file(rig, "has no morph targets: nothing for ARKit weights to drive");
  RetargetReport r;
  // Each mesh's targets -> canonical names (the map first, then the spellings we know).
  std::map<std::string, std::vector<std::string>> canonical;  // mesh -> per target ("" = none)
  std::set<std::string> present, everything;
  for (const RigTargets& m : rig_shapes)
    for (const std::string& n : m.names) {
      std::string c;
      if (const auto it = names.find(n); it != names.end()) {
        if (!canonical_shape_name(it->second)) throw Error("name map: \"" + n + "\" -> \"" + it->second + "\" is no ARKit or Oculus name");
        c = *canonical_shape_name(it->second);
      } else if (const auto k = canonical_shape_name(n)) {
        c = *k;
      }
      canonical[m.mesh].push_back(c);
      everything.insert(n);
      if (c.empty()) {
        r.not_driven.push_back(m.mesh + "/" + n);
      } else {
        present.insert(c);
        r.driven.push_back(n == c ? n : n + " -> " + c);
      }
    }
  if (present.empty()) {
    std::string list;
    for (const std::string& n : everything) list += (list.empty() ? "" : ", ") + n;
    fail_in_file(rig, "none of its morph targets is an ARKit or Oculus shape (it has: " + list +
                          "); give a name map (--names MAP.json) from its names to ARKit's");
  }
  // A rig without a jawOpen target opens its jaw bone, as the renderer does: a rotation channel
  // about the rig's x axis (its left: the chin down for a face looking along +z), jawOpen x
  // character::kJawOpenRadians, composed with the bone's rest rotation in its parent's frame.
  const JawJoint jaw = present.count("jawOpen") ? JawJoint{} : jaw_joint(model);
  if (jaw.node >= 0 && model.nodes[static_cast<size_t>(jaw.node)].matrix.size() == 16) {
    r.not_driven.push_back("jaw bone " + model.nodes[static_cast<size_t>(jaw.node)].name +
                           " (placed by a matrix, which glTF does not let an animation move)");
  } else if (jaw.node >= 0) {
    present.insert("jawOpen");
    r.driven.push_back("jawOpen -> jaw bone " + model.nodes[static_cast<size_t>(jaw.node)].name);
  }
  for (const std::string& n : arkit_shape_names()) {
    bool moves = false;
    for (const arkit::ArkitFrame& f : track.frames) moves = moves || track_value(f, n) > 0.0f;
    if (moves && !present.count(n)) r.missing.push_back(n);
  }

  // The animation: one weights channel per node that shows a mesh with targets.
  std::vector<float> times(track.frames.size());
  for (size_t t = 0; t < times.size(); ++t) times[t] = static_cast<float>(static_cast<double>(t) / track.fps);
  const int input = float_accessor(model, times, TINYGLTF_TYPE_SCALAR, times.size());
  model.accessors[static_cast<size_t>(input)].minValues = {times.front()};
  model.accessors[static_cast<size_t>(input)].maxValues = {times.back()};
  tinygltf::Animation animation;
  animation.name = "speechface";
  for (size_t node = 0; node < model.nodes.size(); ++node) {
    const int mesh_index = model.nodes[node].mesh;
    if (mesh_index < 0) continue;
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(mesh_index)];
    const auto c = canonical.find(mesh.name);
    if (c == canonical.end() || target_count(mesh) == 0) continue;
    std::vector<float> weights;
    weights.reserve(track.frames.size() * c->second.size());
    for (const arkit::ArkitFrame& f : track.frames)
      for (const std::string& name : c->second) weights.push_back(name.empty() ? 0.0f : std::max(0.0f, track_value(f, name)));
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = float_accessor(model, weights, TINYGLTF_TYPE_SCALAR, weights.size());
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = static_cast<int>(node);
    channel.target_path = "weights";
    animation.channels.push_back(channel);
    ++r.meshes;
  }
  if (jaw.node >= 0 && model.nodes[static_cast<size_t>(jaw.node)].matrix.empty()) {
    const glm::quat rest = rest_rotation(model.nodes[static_cast<size_t>(jaw.node)]);
    std::vector<float> rotations;
    rotations.reserve(4 * track.frames.size());
    for (const arkit::ArkitFrame& f : track.frames) {
      const float angle = std::clamp(track_value(f, "jawOpen"), 0.0f, 1.0f) * character::kJawOpenRadians;
      const glm::quat turn = glm::angleAxis(angle, glm::vec3(1.0f, 0.0f, 0.0f));
      const glm::quat local = glm::normalize(glm::inverse(jaw.parent_world) * turn * jaw.parent_world * rest);
      rotations.insert(rotations.end(), {local.x, local.y, local.z, local.w});  // glTF's order
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = float_accessor(model, rotations, TINYGLTF_TYPE_VEC4, track.frames.size());
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = jaw.node;
    channel.target_path = "rotation";
    animation.channels.push_back(channel);
  }
  if (animation.channels.empty()) fail_in_file(rig, "no node shows a mesh with morph targets: nothing to animate");
  model.animations.push_back(animation);
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);
  // A .glb carries its buffer in its binary chunk: a .gltf's data URI or .bin file name would
  // make the writer keep it as text, which readers of the .glb do not look for.
  model.buffers[0].uri.clear();

  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, glb, false, true)) fail_in_file(rig, "tinygltf could not write the animated rig");
  std::string bytes = glb.str();
  r.frames = static_cast<int>(track.frames.size());
  r.bytes = bytes.size();
  if (report) *report = r;
  return bytes;
}

std::map<std::string, std::string> read_name_map(const fs::path& path) {
  if (path.empty()) return {};
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path, "the name map"));
  } catch (const nlohmann::json::exception& e) {
    fail_in_file(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail_in_file(path, "expected an object {\"rig name\": \"ARKit name\", ...}");
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : j.items()) {
    if (!value.is_string() || !canonical_shape_name(value.get<std::string>()))
      fail_in_file(path, "\"" + key + "\": expected an ARKit or Oculus shape name, got " + value.dump());
    out[key] = value.get<std::string>();
  }
  return out;
}

RetargetReport retarget_file(const fs::path& rig, const arkit::ArkitTrack& track,
                             const std::map<std::string, std::string>& names, const fs::path& out) {
  if (out.extension() != ".glb") fail_in_file(out, "expected a .glb output (binary glTF)");
  RetargetReport report;
  const std::string bytes = retarget_glb(rig, track, names, &report);
  write_file_atomic(out, bytes);
  return report;
}

}  // namespace speechface::retarget
