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
// Reads a Live Link Face CSV (ours, or one recorded on an iPhone): the 52 shapes' columns by
// name in any spelling rigs use (EyeBlinkLeft, eyeBlink_L), each within 0..1, the eyes'
// yaw and pitch when present; the frame rate from the timecodes (HH:MM:SS:FF[.mmm], FF
// counting 0 .. fps-1), so the file must span at least one whole second. Errors name the file
// and the line.
ArkitTrack read_live_link_csv(const std::filesystem::path& path);

// {"format": "speechface-arkit", "version": 1, "fps", "arkit_names", "viseme_names",
//  "priors", "frames": [{"arkit": [52], "visemes": [15], "eyes": {...}, "marker_residual_mm",
//  "lip_residual_mm"}]}
void write_arkit_json(const std::filesystem::path& path, const ArkitTrack& track);
// Reads what write_arkit_json writes; errors name the file and the frame.
ArkitTrack read_arkit_json(const std::filesystem::path& path);

// `anim` with the track's shapes (FaceState::shapes: ARKit's 52 then Oculus' 15) on every
// frame: what a character rig renders by. The track must have `anim`'s frames.
scene::Animation with_shapes(scene::Animation anim, const ArkitTrack& track);

// `anim` solved (solve_arkit) on the head folder `head_folder` (load_arkit_head), whose rig
// must have been built for the animation's components: an Error saying to rebuild it else.
// `driven`: the rig the track will drive, when known (solve_arkit).
ArkitTrack solve_on_head(const scene::Animation& anim, const std::filesystem::path& head_folder,
                         const head::Rig* driven = nullptr);
// The track of the file `anim`: one write_arkit_json wrote or a Live Link Face CSV, as it is;
// an animation of the face model (scene::read_animation), solved on `head_folder` for `driven`.
ArkitTrack read_or_solve_track(const std::filesystem::path& anim, const std::filesystem::path& head_folder,
                               const head::Rig* driven = nullptr);

// `anim` solved on `head_folder` and written to `out` (its folder made) as `format`:
// arkit-csv (Live Link Face) or arkit-json; empty: by out's extension (.csv, else json).
// Another format is an Error before anything is solved. Returns the track written.
ArkitTrack write_solved_track(const std::filesystem::path& out, std::string format, const scene::Animation& anim,
                              const std::filesystem::path& head_folder);

// How closely a track remakes the method's face, over its frames (0 without frames).
struct TrackFit {
  double marker_mean_mm = 0, marker_worst_mm = 0;  // the face markers: mean, and the worst frame's
  double lip_mean_mm = 0;
};
TrackFit track_fit(const ArkitTrack& track);

}  // namespace speechface::arkit
