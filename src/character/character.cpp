#include "character/character.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <set>

#include "core/error.h"
#include "core/file.h"
#include "core/shape_names.h"
#include "head/head_geometry.h"

namespace speechface::character {
namespace fs = std::filesystem;

namespace {

// Millimetres per unit of the file's coordinates. glTF is metres by its specification; FBX
// names its unit as centimetres per unit (UnitScaleFactor, 1 = cm), and assimp leaves the
// coordinates in it. Other formats carry no unit assimp reports: taken as metres, glTF's.
double mm_per_unit(const aiScene& scene, const std::string& ext) {
  if (ext == ".fbx") {
    float cm = 1.0f;  // assimp keeps it as a float
    if (scene.mMetaData && scene.mMetaData->Get("UnitScaleFactor", cm) && cm > 0.0f && std::isfinite(cm)) return 10.0 * cm;
    return 10.0;
  }
  return 1000.0;
}

glm::vec3 to_glm(const aiVector3D& v) { return {v.x, v.y, v.z}; }

// A texture as the renderer samples it: 8-bit RGBA, sRGB-encoded (what colour images in
// character files are: glTF says so for base colour, FBX tools write them so). `name`: the
// file, or the format hint of `bytes`. Throws Error saying why it is not one.
head::ObjectTexture decode_image(const std::string& name, const void* bytes, size_t size) {
  std::unique_ptr<OIIO::ImageInput> in;
  OIIO::Filesystem::IOMemReader memory(const_cast<void*>(bytes), size);
  in = bytes ? OIIO::ImageInput::open(name, nullptr, &memory) : OIIO::ImageInput::open(name);
  if (!in) throw Error("does not decode (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  // 8K a side at most: the renderer filters textures in float (1 GiB at 8K) before it
  // resizes them to its 4K limit (render/textures.h).
  if (spec.width <= 0 || spec.height <= 0 || spec.width > 8192 || spec.height > 8192 || spec.nchannels < 1)
    throw Error("is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " (at most 8192 a side are read)");
  const size_t n = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height);
  std::vector<uint8_t> pixels(n * static_cast<size_t>(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data()))
    throw Error("does not decode (" + in->geterror() + ")");
  head::ObjectTexture t;
  t.width = spec.width;
  t.height = spec.height;
  t.rgba.resize(n * 4);
  const size_t nc = static_cast<size_t>(spec.nchannels);
  for (size_t p = 0; p < n; ++p) {
    for (size_t c = 0; c < 3; ++c) t.rgba[p * 4 + c] = pixels[p * nc + std::min(c, nc == 2 ? size_t{0} : nc - 1)];
    t.rgba[p * 4 + 3] = nc == 4 ? pixels[p * nc + 3] : (nc == 2 ? pixels[p * nc + 1] : 255);
  }
  return t;
}

// A character's texture is optional: one that does not decode leaves its material's colour.
std::optional<head::ObjectTexture> decode_texture(const fs::path& file, const std::string& name, const void* bytes,
                                                  size_t size) {
  try {
    return decode_image(name, bytes, size);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: the texture %s %s; its material's colour is used\n", file.c_str(), name.c_str(), e.what());
    return std::nullopt;
  }
}

// The material's base-colour texture: embedded in the file ("*0", or a name assimp kept with
// the bytes), else a file beside the character (by the path it gives, then by its last name:
// exporters write the artist's own absolute paths, "E:\Projects\...\head.png").
std::optional<head::ObjectTexture> material_texture(const aiScene& scene, const aiMaterial& m, const fs::path& file) {
  aiString path;
  if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &path) != AI_SUCCESS && m.GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS)
    return std::nullopt;
  const std::string name = path.C_Str();
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(path.C_Str())) {
    if (embedded->mHeight != 0) return std::nullopt;  // raw texels: exporters do not write these
    const std::string hint = embedded->achFormatHint[0] ? embedded->achFormatHint : "png";
    return decode_texture(file, "embedded." + hint, embedded->pcData, embedded->mWidth);
  }
  std::string last = name.substr(name.find_last_of("/\\") == std::string::npos ? 0 : name.find_last_of("/\\") + 1);
  for (const fs::path& candidate : {file.parent_path() / name, file.parent_path() / last}) {
    std::error_code ec;
    if (!fs::is_regular_file(candidate, ec)) continue;
    require_regular_file(candidate, "the texture", kMaxImageFileBytes);
    return decode_texture(file, candidate.string(), nullptr, 0);
  }
  std::fprintf(stderr, "%s: its texture %s is neither embedded nor beside it; its material's colour is used\n",
               file.c_str(), name.c_str());
  return std::nullopt;
}

// A mesh's material: its base-colour texture, if any, and its colour: glTF's baseColorFactor
// (which multiplies the texture), else the diffuse colour when there is no texture; white
// for a texture without a factor (FBX: the texture is the colour).
struct MeshMaterial {
  std::optional<glm::vec3> colour;
  std::optional<head::ObjectTexture> texture;
};
MeshMaterial mesh_material(const aiScene& scene, const aiMesh& mesh, const fs::path& file) {
  MeshMaterial out;
  if (mesh.mMaterialIndex >= scene.mNumMaterials) return out;
  const aiMaterial& m = *scene.mMaterials[mesh.mMaterialIndex];
  aiColor4D factor(1.0f, 1.0f, 1.0f, 1.0f), diffuse;
  const bool has_factor = m.Get(AI_MATKEY_BASE_COLOR, factor) == AI_SUCCESS;
  const bool has_diffuse = m.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS;
  if (mesh.HasTextureCoords(0)) out.texture = material_texture(scene, m, file);
  if (has_factor || out.texture) out.colour = glm::vec3(factor.r, factor.g, factor.b);
  else if (has_diffuse) out.colour = glm::vec3(diffuse.r, diffuse.g, diffuse.b);
  return out;
}

// One mesh placed by a node: the mesh and its world transform.
struct Instance {
  const aiMesh* mesh;
  aiMatrix4x4 world;
  std::string name;
};

// The shape name of an instance's morph target `a`: the file's, or one made from the mesh's
// name when the file gives none.
std::string target_name(const Instance& inst, unsigned a) {
  std::string name = anim_mesh_shape_name(inst.mesh->mAnimMeshes[a]->mName.C_Str());
  return name.empty() ? inst.name + "_target" + std::to_string(a) : name;
}

// The jaw bone: the shallowest node named like a jaw (names_a_jaw_bone) that deforms a mesh
// itself or through a bone under it, and the names of it and every node under it (the lower
// teeth and the tongue open with it).
struct JawBone {
  const aiNode* node = nullptr;
  std::set<std::string> moving;
};
JawBone find_jaw_bone(const aiScene& scene, const std::vector<Instance>& instances) {
  std::set<std::string> deforming;
  for (const Instance& i : instances)
    for (unsigned b = 0; b < i.mesh->mNumBones; ++b)
      if (i.mesh->mBones[b]->mNumWeights > 0) deforming.insert(i.mesh->mBones[b]->mName.C_Str());
  JawBone jaw;
  if (deforming.empty()) return jaw;
  auto names_under = [](const aiNode& node) {
    std::set<std::string> out;
    std::vector<const aiNode*> stack{&node};
    while (!stack.empty()) {
      const aiNode* n = stack.back();
      stack.pop_back();
      out.insert(n->mName.C_Str());
      for (unsigned c = 0; c < n->mNumChildren; ++c) stack.push_back(n->mChildren[c]);
    }
    return out;
  };
  std::deque<const aiNode*> queue{scene.mRootNode};  // breadth first: the shallowest match wins
  while (!queue.empty()) {
    const aiNode* n = queue.front();
    queue.pop_front();
    if (names_a_jaw_bone(n->mName.C_Str())) {
      std::set<std::string> under = names_under(*n);
      if (std::any_of(under.begin(), under.end(), [&](const std::string& b) { return deforming.count(b) > 0; })) {
        jaw.node = n;
        jaw.moving = std::move(under);
        return jaw;
      }
    }
    for (unsigned c = 0; c < n->mNumChildren; ++c) queue.push_back(n->mChildren[c]);
  }
  return jaw;
}

// A node's transform in the file's world (its rest pose).
aiMatrix4x4 world_of(const aiNode& node) {
  aiMatrix4x4 m = node.mTransformation;
  for (const aiNode* p = node.mParent; p; p = p->mParent) m = p->mTransformation * m;
  return m;
}

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, std::vector<Instance>& out) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh* mesh = scene.mMeshes[node.mMeshes[i]];
    std::string name = mesh->mName.length ? mesh->mName.C_Str() : node.mName.C_Str();
    if (name.empty()) name = "mesh" + std::to_string(out.size());
    out.push_back({mesh, world, name});
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], world, out);
}

}  // namespace

bool names_a_jaw_bone(std::string_view name) {
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("jaw") != std::string::npos;
}

bool is_character_file(const fs::path& path) {
  const std::string e = lower_extension(path);
  return e == ".glb" || e == ".gltf" || e == ".fbx" || e == ".dae";
}

std::string anim_mesh_shape_name(const std::string& anim_mesh_name) {
  const size_t dot = anim_mesh_name.rfind('.');
  return dot == std::string::npos ? anim_mesh_name : anim_mesh_name.substr(dot + 1);
}

Character read_character(const fs::path& path) {
  require_regular_file(path, "the character", kMaxImageFileBytes);
  Assimp::Importer importer;
  // Polygons as the artist made them (quads refine best), no welding: corners are welded
  // below by position and shapes, so that UV seams do not cut the surface.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) fail_in_file(path, std::string("cannot read the character: ") + importer.GetErrorString());
  std::vector<Instance> instances;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), instances);
  std::erase_if(instances, [](const Instance& i) { return i.mesh->mNumVertices == 0 || !(i.mesh->mPrimitiveTypes & (aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON)); });
  if (instances.empty()) fail_in_file(path, "the character has no polygon meshes");
  if (instances.size() > head::kMaxObjects)
    fail_in_file(path, std::to_string(instances.size()) + " meshes; the renderer draws at most " +
                           std::to_string(head::kMaxObjects) + " (join some in the modelling tool)");

  Character out;
  const std::string ext = lower_extension(path);
  out.mm_per_unit = mm_per_unit(*scene, ext);
  const float scale = static_cast<float>(out.mm_per_unit);

  // Every shape name of the character, in order of first appearance.
  std::vector<std::string> shape_names;
  for (const Instance& i : instances)
    for (unsigned a = 0; a < i.mesh->mNumAnimMeshes; ++a) {
      const aiAnimMesh* am = i.mesh->mAnimMeshes[a];
      if (!am->mVertices || am->mNumVertices != i.mesh->mNumVertices)
        fail_in_file(path, "mesh \"" + i.name + "\": morph target " + std::to_string(a) + " has " +
                               std::to_string(am->mNumVertices) + " vertices, the mesh " + std::to_string(i.mesh->mNumVertices));
      const std::string name = target_name(i, a);
      if (std::find(shape_names.begin(), shape_names.end(), name) == shape_names.end()) shape_names.push_back(name);
    }

  // A jaw bone opens the jaw only where no jawOpen shape does (both would open it twice).
  const bool has_jaw_open = std::any_of(shape_names.begin(), shape_names.end(), [](const std::string& n) {
    return canonical_shape_name(n).value_or("") == "jawOpen";
  });
  const JawBone jaw = has_jaw_open ? JawBone{} : find_jaw_bone(*scene, instances);
  std::vector<float> jaw_weight;  // per cage vertex
  std::optional<glm::vec3> jaw_pivot;

  head::Mesh& cage = out.rig.cage;
  std::vector<std::vector<glm::vec3>> deltas;  // per cage vertex, per shape
  std::vector<std::string> used_names;
  for (const Instance& inst : instances) {
    const aiMesh& mesh = *inst.mesh;
    std::string group = inst.name;
    for (int n = 2; std::find(used_names.begin(), used_names.end(), group) != used_names.end(); ++n)
      group = inst.name + "_" + std::to_string(n);
    used_names.push_back(group);
    const int group_index = static_cast<int>(cage.groups.size());
    cage.groups.push_back(group);
    aiMatrix3x3 linear(inst.world);
    std::vector<int> shape_of_anim(mesh.mNumAnimMeshes);
    for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
      const std::string name = target_name(inst, a);
      shape_of_anim[a] = static_cast<int>(std::find(shape_names.begin(), shape_names.end(), name) - shape_names.begin());
    }
    // Weld the mesh's vertices that share a position and every shape's position: assimp's
    // FBX reader gives one vertex per face corner.
    std::map<std::array<float, 3>, std::vector<int>> by_position;
    std::vector<int> cage_vertex(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D w = inst.world * mesh.mVertices[v];
      const glm::vec3 p = to_glm(w) * scale;
      std::vector<glm::vec3> d(shape_names.size(), glm::vec3(0.0f));
      for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a)
        d[static_cast<size_t>(shape_of_anim[a])] = to_glm(linear * (mesh.mAnimMeshes[a]->mVertices[v] - mesh.mVertices[v])) * scale;
      std::vector<int>& same = by_position[{p.x, p.y, p.z}];
      int found = -1;
      for (int c : same)
        if (deltas[static_cast<size_t>(c)] == d) found = c;
      if (found < 0) {
        found = cage.vertex_count();
        cage.positions.emplace_back(p.x, p.y, p.z);
        deltas.push_back(std::move(d));
        same.push_back(found);
      }
      cage_vertex[v] = found;
    }
    if (jaw.node) {
      // Each vertex's share of the jaw: the summed skin weights of the jaw's bones. The pivot
      // is the jaw bone's origin where the mesh was bound to it (its offset matrix maps the
      // mesh into the bone), else its rest pose.
      std::vector<float> share(mesh.mNumVertices, 0.0f);
      for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone& bone = *mesh.mBones[b];
        if (!jaw.moving.count(bone.mName.C_Str())) continue;
        for (unsigned k = 0; k < bone.mNumWeights; ++k)
          if (bone.mWeights[k].mVertexId < mesh.mNumVertices) share[bone.mWeights[k].mVertexId] += bone.mWeights[k].mWeight;
        if (!jaw_pivot && bone.mName == jaw.node->mName) {
          aiMatrix4x4 bind = bone.mOffsetMatrix;
          jaw_pivot = to_glm(inst.world * bind.Inverse() * aiVector3D(0.0f)) * scale;
        }
      }
      jaw_weight.resize(cage.positions.size(), 0.0f);
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        float& w = jaw_weight[static_cast<size_t>(cage_vertex[v])];
        w = std::max(w, std::clamp(share[v], 0.0f, 1.0f));
      }
    }
    const bool uvs = mesh.HasTextureCoords(0);
    std::map<std::array<float, 2>, int> uv_index;  // corners sharing a UV share its entry
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;
      // A face that welding collapsed (two corners on one vertex) cannot be refined.
      std::vector<int> corners;
      for (unsigned k = 0; k < face.mNumIndices; ++k) corners.push_back(cage_vertex[face.mIndices[k]]);
      std::vector<int> sorted = corners;
      std::sort(sorted.begin(), sorted.end());
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;
      cage.face_sizes.push_back(static_cast<int>(corners.size()));
      cage.face_group.push_back(group_index);
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        cage.face_vertices.push_back(corners[k]);
        const aiVector3D t = uvs ? mesh.mTextureCoords[0][face.mIndices[k]] : aiVector3D(0.0f);
        const auto [it, added] = uv_index.try_emplace({t.x, t.y}, static_cast<int>(cage.uvs.size()));
        if (added) cage.uvs.emplace_back(t.x, t.y);
        cage.face_uvs.push_back(it->second);
      }
    }
    MeshMaterial material = mesh_material(*scene, mesh, path);
    if (material.colour) out.base_colours[group] = *material.colour;
    if (material.texture) out.textures[group] = std::move(*material.texture);
  }

  for (size_t s = 0; s < shape_names.size(); ++s) {
    head::Shape shape;
    shape.name = shape_names[s];
    for (size_t v = 0; v < deltas.size(); ++v)
      if (glm::length(deltas[v][s]) > 1e-6f) {
        shape.vertices.push_back(static_cast<int>(v));
        shape.deltas.emplace_back(deltas[v][s].x, deltas[v][s].y, deltas[v][s].z);
      }
    out.rig.shapes.push_back(std::move(shape));
  }

  // The mouth: the midpoint of mouthClose's lip middles (head::lip_middles) becomes the
  // origin (the renderer's cavity shading measures depth behind it, as on the default head).
  if (const auto [upper, lower] = head::lip_middles(out.rig.shapes); upper >= 0 && lower >= 0) {
    const Eigen::Vector3f m = 0.5f * (cage.positions[static_cast<size_t>(upper)] + cage.positions[static_cast<size_t>(lower)]);
    out.mouth = {m.x(), m.y(), m.z()};
    out.mouth_found = true;
  }
  if (out.mouth_found)
    for (Eigen::Vector3f& p : cage.positions) p -= Eigen::Vector3f(out.mouth.x, out.mouth.y, out.mouth.z);

  if (jaw.node) {
    const glm::vec3 pivot = jaw_pivot.value_or(to_glm(world_of(*jaw.node) * aiVector3D(0.0f)) * scale) - out.mouth;
    out.jaw_bone = jaw.node->mName.C_Str();
    if (!(std::abs(pivot.x) < 1e6f && std::abs(pivot.y) < 1e6f && std::abs(pivot.z) < 1e6f))
      fail_in_file(path, "the jaw bone \"" + out.jaw_bone + "\" has no usable bind pose (its origin is not a finite point within 1 km)");
    out.rig.jaw.pivot = Eigen::Vector3f(pivot.x, pivot.y, pivot.z);
    out.rig.jaw.axis = Eigen::Vector3f::UnitX();  // the character's left: turning the chin down (glTF's +y up, +z forward)
    for (size_t v = 0; v < jaw_weight.size(); ++v)
      if (jaw_weight[v] > 0.0f) {
        out.rig.jaw.vertices.push_back(static_cast<int>(v));
        out.rig.jaw.weights.push_back(jaw_weight[v]);
      }
  }

  try {
    out.rig.validate("the character");
  } catch (const Error& e) {
    fail_in_file(path, e.what());
  }
  return out;
}

head::ObjectTexture read_texture(const fs::path& image) {
  require_regular_file(image, "the texture", kMaxImageFileBytes);
  try {
    return decode_image(image.string(), nullptr, 0);
  } catch (const Error& e) {
    fail_in_file(image, std::string("the texture ") + e.what());
  }
}

}  // namespace speechface::character
