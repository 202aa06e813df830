// A user's own character made to speak: their glTF/GLB (read with tinygltf) or any rig
// assimp reads (FBX, COLLADA, ...: converted to glTF by assimp's own exporter), with an
// added animation of its morph-target weights by name from an ARKit track. Nothing else in
// a .glb is changed; what the rig lacks, or carries beyond ARKit and Oculus, is reported
// (docs/retarget.md).
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "arkit/arkit_head.h"

namespace speechface::retarget {

// How the rig's morph targets met the track's shapes.
struct RetargetReport {
  std::vector<std::string> driven;     // rig names that got a channel ("eyeBlink_L -> eyeBlinkLeft")
  std::vector<std::string> not_driven; // rig targets no ARKit/Oculus name matched (held at 0)
  std::vector<std::string> missing;    // ARKit shapes the track moves that the rig does not have
  int meshes = 0, frames = 0;
  size_t bytes = 0;
};

// A rig's morph targets as the retargeting sees them: per mesh with targets, its name and
// its target names (glTF's mesh.extras.targetNames, assimp's anim-mesh names).
struct RigTargets {
  std::string mesh;
  std::vector<std::string> names;
};

// `names`: the rig's name -> an ARKit or Oculus name, for spellings canonical_shape_name does
// not know (a name map file, read_name_map). Throws Error naming `rig` when it has no morph
// targets or none of them is an ARKit or Oculus shape (the error lists what it has).
// The .glb bytes.
std::string retarget_glb(const std::filesystem::path& rig, const arkit::ArkitTrack& track,
                         const std::map<std::string, std::string>& names, RetargetReport* report = nullptr);

// The rig's morph targets (for reports and tests), by the same reader retarget_glb uses.
std::vector<RigTargets> rig_targets(const std::filesystem::path& rig);

// A JSON object {"rig name": "ARKit or Oculus name", ...}; errors name the file and the entry.
// An empty path (no --names): no map.
std::map<std::string, std::string> read_name_map(const std::filesystem::path& path);

// Reads RIG and TRACK, writes OUT (.glb) atomically.
RetargetReport retarget_file(const std::filesystem::path& rig, const arkit::ArkitTrack& track,
                             const std::map<std::string, std::string>& names, const std::filesystem::path& out);

}  // namespace speechface::retarget
