// A user's own character file (glTF/GLB, FBX, COLLADA: read with assimp) as a rig the
// renderer draws: its meshes welded into one control cage (a group per mesh instance), its
// morph targets as the rig's named shapes under the file's own names, in millimetres with
// the origin between the lips (docs/retarget.md). No face model: the animation drives the
// character by its ARKit / Oculus shape weights, and a character without a jawOpen shape by
// its jaw bone, when it has one.
#pragma once
#include <glm/vec3.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "head/head_geometry.h"
#include "head/rig_file.h"

namespace speechface::character {

// True for the files read here (.glb, .gltf, .fbx, .dae, any case): a scene's [head] rig
// may name one instead of a rig.json or an OBJ.
bool is_character_file(const std::filesystem::path& path);

// The rotation ARKit's jawOpen = 1 stands for (radians): how far a jaw bone turns at full
// jawOpen when an animation gives shapes but no jaw angle. The angle arkit::ArkitHead
// measures on the hm08 jawOpen target of the shipped head (0.454 rad); a test holds the two
// together.
inline constexpr float kJawOpenRadians = 0.454f;

// A node's name that names a jaw bone, in any case: "Jaw", "CC_Base_JawRoot", "DEF-jaw",
// "FACIAL_C_Jaw". The renderer (read_character) and `retarget` find a rig's jaw by it.
bool names_a_jaw_bone(std::string_view name);

struct Character {
  head::Rig rig;  // cage (groups = meshes), shapes (morph targets by the file's names)
  // Per group: the material's base colour (linear; with a texture, what multiplies it: glTF's
  // baseColorFactor, white for FBX) and its base-colour texture. Absent: none in the file.
  std::map<std::string, glm::vec3> base_colours;
  std::map<std::string, head::ObjectTexture> textures;
  double mm_per_unit = 1.0;        // the file's units, as millimetres
  glm::vec3 mouth{0.0f};           // where the lips met, in the file's frame (mm): now the origin
  bool mouth_found = false;        // from the mouthClose shape; without it the origin is the file's
  // The skinned jaw, when the character has no jawOpen shape: the bone's name ("" none); the
  // rig's jaw (rig.jaw) then holds its pivot, the lateral axis and the vertices it and the
  // bones under it (lower teeth, tongue) move, by their skin weights.
  std::string jaw_bone;
};

// The morph target's shape name of an assimp anim mesh: FBX blend-shape channels come as
// "DEFORMER.CHANNEL", the channel is the shape.
std::string anim_mesh_shape_name(const std::string& anim_mesh_name);

// An image file (PNG, JPEG, ...: what OpenImageIO reads, at most 8K a side) as a base-colour
// texture, sRGB-encoded. Throws Error naming the file.
head::ObjectTexture read_texture(const std::filesystem::path& image);

// Reads `path`; errors name it: not readable, no meshes, more meshes than the renderer draws,
// a mesh whose morph targets do not match its vertices.
Character read_character(const std::filesystem::path& path);

}  // namespace speechface::character
