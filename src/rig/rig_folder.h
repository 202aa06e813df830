// The files around build_rig: `rig build` reads a head mesh, its marker binding and a face
// model, takes the head's followers (brows, lashes) and named shapes (eyelids) from beside
// the mesh, copies the textures in, and writes a self-contained rig folder (head/rig_file.h).
// And the default head's folder (`head make`): MakeHuman's or the procedural one.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "head/rig_file.h"
#include "rig/head_generator.h"
#include "rig/rig_builder.h"

namespace speechface::rig {

struct RigFolderOptions {
  std::filesystem::path mesh;     // OBJ with groups; followers.json and shapes.json beside it are used
  std::filesystem::path binding;  // marker binding (TOML) of the mesh
  std::filesystem::path model;    // model folder with face.json
  std::filesystem::path out;      // the rig folder to write
  std::filesystem::path shapes;   // named shapes instead of the mesh's shapes.json; empty: that one, if any
  std::vector<std::string> textures;  // GROUP=FILE: a group's base colour, copied into OUT as GROUP.ext
  RigBuildOptions rig;
};
struct RigFolder {
  head::Rig rig;
  RigBuildReport report;
};
// Throws Error (a --texture naming no group of the mesh, or not GROUP=FILE, by its text).
RigFolder build_rig_folder(const RigFolderOptions& options);

// `rig info`: the cage (vertices, faces, units; per group its faces, refinement limit and
// texture), each component's range, the vertices its PCA'+ and PCA'- shapes move and its
// jaw rotation, and the jaw's pivot and axis. Lines of text, each ending in a newline.
std::string summarize_rig(const head::Rig& rig);
// The same for `rig`, a rig folder or its rig.json (what `rig info` is given).
std::string summarize_rig(const std::filesystem::path& rig);

struct DefaultHeadOptions {
  std::filesystem::path out = "assets/head";
  std::string style = "makehuman";  // or "procedural"
  // makehuman: MakeHuman's data folder (base.obj), its marker binding, and the ARKit / Oculus
  // .target files on base.obj (empty: none; their LICENSE is copied as OUT/arkit-LICENSE).
  std::filesystem::path source = "../shared/data/makehuman";
  std::filesystem::path binding = "assets/makehuman/binding.toml";
  std::filesystem::path arkit = "../shared/data/arkit/hm08-targets";
  int meridians = HeadOptions{}.meridians;  // procedural
};
// head.obj + binding.toml (+ the style's other files) into options.out. Throws Error.
GeneratedHead make_default_head(const DefaultHeadOptions& options);

}  // namespace speechface::rig
