// The default head's ARKit face: its rig (the method's difference shapes and jaw), ARKit's
// 52 and Oculus' 15 shapes on the same vertices (assets/head/arkit.json) and its markers, and
// the solve that turns the method's face, frame by frame, into those shapes' weights
// (docs/retarget.md). What a user's ARKit character then plays (retarget/).
#pragma once
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <utility>
#include <string>
#include <vector>

#include "arkit/shape_solve.h"
#include "head/rig_file.h"
#include "rig/binding.h"
#include "scene/animation.h"

namespace speechface::arkit {

struct ArkitHead {
  head::Rig rig;                           // HEAD/rig: the method's face on the head
  std::vector<head::Shape> arkit;          // 52, in arkit_shape_names() order
  std::vector<head::Shape> visemes;        // 15, in oculus_viseme_names() order
  std::vector<rig::MarkerBinding> markers; // the face markers (the paper's 14), on the cage
  std::vector<int> fit_points;             // cage vertices the solve fits (the moving skin)
  std::vector<int> lip_points;             // of those, the lips' vermilion (rig lips >= 0.5)
  float jaw_open_radians = 0.0f;           // the jaw rotation ARKit's jawOpen = 1 stands for
  float eye_look_radians = 0.0f;           // the gaze eyeLookOut/In/Up/Down = 1 stand for
};

// HEAD: a head folder with rig/rig.json, arkit.json and binding.toml (assets/head). Errors
// name the file; a head without arkit.json gets one saying `speechface head make` writes it.
ArkitHead load_arkit_head(const std::filesystem::path& head_folder);

// One frame of ARKit / Oculus weights, the eyes' rotations, and how well they fit.
struct ArkitFrame {
  std::array<float, 52> arkit{};    // arkit_shape_names() order, each in [0, 1]
  std::array<float, 15> visemes{};  // oculus_viseme_names() order, each in [0, 1]
  float left_eye_yaw = 0, left_eye_pitch = 0, right_eye_yaw = 0, right_eye_pitch = 0;  // radians
  float marker_residual_mm = 0;     // mean over the face markers: method's face vs ARKit face
  float lip_residual_mm = 0;        // mean over the lips' vertices
};

struct ArkitTrack {
  double fps = 25.0;
  std::vector<ArkitFrame> frames;
  SolvePriors priors, viseme_priors;  // as chosen (choose_priors_by_cross_validation)
  double prior_held_out_rms_mm = 0, unregularised_held_out_rms_mm = 0;
};

// The method's face on the head's cage at `face` (difference shapes + jaw), the cage's own
// positions for every vertex.
std::vector<Eigen::Vector3f> method_face(const head::Rig& rig, const scene::FaceState& face, bool has_jaw);

// Solves every frame of `anim` (PCA weights of the head's model) into ARKit weights: jawOpen
// from the jaw angle, blinks, gaze and brows from their channels, every other mouth, jaw,
// cheek and nose shape by ShapeSolver on the fit points with priors chosen by
// cross-validation on faces drawn from the model's range (never the animation itself; only
// the temporal prior is chosen on the sequence, by leaving frames out). The visemes: their
// own solve on the whole face. `driven`: the rig the weights will drive, when known (a
// scene's character, retarget's --rig): the lip-parting bound then also holds on its lips.
ArkitTrack solve_arkit(const ArkitHead& head, const scene::Animation& anim, const head::Rig* driven = nullptr);

// The default head's cage moved by a frame's ARKit weights (what a rig with these shapes shows).
std::vector<Eigen::Vector3f> arkit_face(const ArkitHead& head, const ArkitFrame& frame);

// A marker's position on cage positions (its face's barycentric point).
Eigen::Vector3f marker_position(const rig::MarkerBinding& marker, const std::vector<Eigen::Vector3f>& positions);

}  // namespace speechface::arkit
