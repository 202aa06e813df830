// The animation file (ANIM): per output frame the PCA weights and the jaw angle.
// JSON (docs/animation-format.md) or CSV with a header "frame,time,w1..wK,jaw_degrees".
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace speechface::scene {

struct Animation {
  double fps = 25.0;
  int components = 0;
  std::vector<FaceState> frames;  // frame n shows time n / fps
  // False when the file carries no jaw angle: the renderer then derives it from the
  // weights with the rig's degrees per weight (the jaw follows the face parameters).
  bool has_jaw = true;

  // The face at `seconds` (linear between frames, held at the ends).
  FaceState at_time(double seconds) const;
  double duration() const { return frames.empty() ? 0.0 : static_cast<double>(frames.size()) / fps; }
};

Animation read_animation(const std::filesystem::path& path);  // by extension: .json / .csv
void write_animation_json(const std::filesystem::path& path, const Animation& anim);
void write_animation_csv(const std::filesystem::path& path, const Animation& anim);

}  // namespace speechface::scene
