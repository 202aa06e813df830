// ARKit tracks on disk: Live Link Face's CSV (what Unreal's Live Link Face importer and the
// Blender add-ons that read it take) and speechface's own JSON (docs/retarget.md).
#pragma once
#include <filesystem>
#include <string>

#include "arkit/arkit_head.h"

namespace speechface::arkit {

// Live Link Face's columns: Timecode, BlendShapeCount, the 52 shapes capitalised
// ("EyeBlinkLeft" ... "TongueOut"), then HeadYaw/Pitch/Roll and each eye's Yaw/Pitch/Roll.
const std::vector<std::string>& live_link_columns();
// The CSV text: one row per frame, timecode HH:MM:SS:FF.mmm at the track's rate, head
// rotations 0 (the method's face is head-stabilised), eye rotations in radians.
std::string live_link_csv(const ArkitTrack& track);
void write_live_link_csv(const std::filesystem::path& path, const ArkitTrack& track);

// {"format": "speechface-arkit", "version": 1, "fps", "arkit_names", "viseme_names",
//  "priors", "frames": [{"arkit": [52], "visemes": [15], "eyes": {...}, "marker_residual_mm",
//  "lip_residual_mm"}]}
void write_arkit_json(const std::filesystem::path& path, const ArkitTrack& track);
// Reads what write_arkit_json writes; errors name the file and the frame.
ArkitTrack read_arkit_json(const std::filesystem::path& path);

// `anim` with the track's shapes (FaceState::shapes: ARKit's 52 then Oculus' 15) on every
// frame: what a character rig renders by. The track must have `anim`'s frames.
scene::Animation with_shapes(scene::Animation anim, const ArkitTrack& track);

}  // namespace speechface::arkit
