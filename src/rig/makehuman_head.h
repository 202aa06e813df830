// The default head from MakeHuman's CC0 hm08 base mesh (../shared/data/makehuman): the head
// region of the body above the neck cut, its eyes, teeth and tongue, in mm, groups named the
// way the rig and the materials expect. `speechface head make` (the default style) writes it
// to assets/head/ with its marker binding, so the product ships the asset and never needs
// ../shared at run time. Provenance and licence: assets/head/PROVENANCE.md, docs/head-model.md.
// A head maker lives in rig/ (not head/, which reads heads) because it makes the marker
// binding the rig builder consumes (rig/binding.h): `speechface head make` is authoring.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <map>

#include "head/mesh.h"
#include "rig/head_generator.h"

namespace speechface::rig {

// The head region of base.obj in `makehuman_dir`, in mm, in MakeHuman's frame (x to the
// subject's left, y up, z forward): body faces whose corners all lie above `neck_cut_dm`
// (and, within 3 cm of it, inside the neck's column: no shoulder faces)
// (MakeHuman's units), and the eye, teeth and tongue helpers, renamed skin, eye_left,
// eye_right, teeth_upper, teeth_lower, tongue. Throws Error naming the file when a group is
// missing.
head::Extracted makehuman_head_region(const std::filesystem::path& makehuman_dir, float neck_cut_dm = 6.0f);

// A MakeHuman .target file ("index dx dy dz" lines, '#' comments): base.obj vertex index ->
// its delta in mm. Errors name the file and line.
std::map<int, Eigen::Vector3f> read_makehuman_target(const std::filesystem::path& file);

// Where the default head's neck is cut: low enough that the neck leaves a portrait's frame
// at the bottom, above the shoulders.
constexpr float kDefaultHeadNeckCutDm = 5.8f;

// The head region moved so the origin is the middle of the closed mouth line (as the
// procedural head's), with the markers of `binding` (a binding of base.obj in its own
// units, e.g. assets/makehuman/binding.toml) moved with it and snapped onto the skin.
// `arkit_targets`: a folder of ARKit / Oculus .target files on base.obj (../shared/data/arkit/
// hm08-targets), read into GeneratedHead::arkit_shapes; empty: none.
GeneratedHead import_makehuman_head(const std::filesystem::path& makehuman_dir,
                                    const std::filesystem::path& binding,
                                    const std::filesystem::path& arkit_targets = {});

// head.obj + binding.toml + PROVENANCE.md (+ arkit.json when the head has ARKit shapes) into `folder`.
void write_makehuman_head(const GeneratedHead& head,
                          const std::filesystem::path& binding, const std::filesystem::path& folder);

}  // namespace speechface::rig
