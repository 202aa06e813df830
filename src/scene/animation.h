// The animation file (ANIM): per output frame the PCA weights, the jaw angle and, optionally,
// the eyes' named channels (blink_left, blink_right, gaze_yaw_degrees, gaze_pitch_degrees,
// brow_raise_left, brow_raise_right) and ARKit / Oculus shape weights (jawOpen, viseme_aa, ...).
// JSON (docs/animation-format.md) or CSV with a header
// "frame,time,w1..wK[,jaw_degrees][,channels][,shapes]".
#pragma once
#include <filesystem>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace speechface::scene {

// What an animation file may hold (docs/reliability.md): a rate a render can reach and
// face numbers within scene.h's kMaxFaceWeight / kMaxJawDegrees, all finite. A CSV's rate is
// its rows' step, which must be even.
inline constexpr double kMinAnimationFps = 1.0, kMaxAnimationFps = 1000.0;
inline constexpr int kMaxComponents = 1000;

struct Animation {
  double fps = 25.0;
  int components = 0;
  std::vector<FaceState> frames;  // frame n shows time n / fps
  // False when the file carries no jaw angle: the renderer then derives it from the
  // weights with the rig's degrees per weight (the jaw follows the face parameters).
  bool has_jaw = true;
  // True when the file carries the eye channels (FaceState::eyes); false: eyes at rest.
  bool has_eyes = false;
  // True when the frames carry ARKit / Oculus shape weights (FaceState::shapes, solved by
  // arkit/ for a character rig).
  bool has_shapes = false;

  // The face at `seconds` (linear between frames, held at the ends).
  FaceState at_time(double seconds) const;
  double duration() const { return frames.empty() ? 0.0 : static_cast<double>(frames.size()) / fps; }
};

// `seconds` of the face at rest (every weight 0) at `fps`: what eye and brow motion are laid on.
Animation rest_animation(double seconds, double fps, int components);

// The eye channels' names in files, in FaceState::eyes order.
const std::vector<std::string>& eye_channel_names();

// The share of a rig's named shape in a frame: "blink_left" / "blink_right" from the lids,
// "brow_raise_left" / "brow_raise_right" from the brows, an ARKit or Oculus name in any
// spelling core/shape_names.h knows ("eyeBlink_L") from the frame's shapes, 0 for a shape
// nothing drives.
float shape_share(const FaceState& face, const std::string& shape_name);

// The unit gaze direction of a frame in the head's frame (+z straight ahead).
glm::vec3 gaze_direction(const EyeState& eyes);

Animation read_animation(const std::filesystem::path& path);  // by extension: .json / .csv
void write_animation_json(const std::filesystem::path& path, const Animation& anim);
// The JSON document write_animation_json writes, for writers that add keys of their own
// (readers ignore extra keys, e.g. the 100 Hz debug track of `speechface animate`).
nlohmann::json animation_to_json(const Animation& anim);
void write_animation_csv(const std::filesystem::path& path, const Animation& anim);

}  // namespace speechface::scene
