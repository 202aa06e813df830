// Renders frames of a deformable head on the GPU, in the order the product defines:
// morph (compute) -> jaw (compute) -> OpenSubdiv stencils (compute) -> normals
// (compute gather) -> shadow map -> raster with MSAA resolve -> readback.
// GPU buffers are created once per head; a frame uploads only its weights.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <optional>

#include "render/environment.h"
#include "render/exr.h"
#include "head/head_geometry.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace speechface::render {

struct Lighting {
  std::vector<scene::Light> lights;        // at most 4
  std::vector<scene::Material> materials;  // one per head::HeadGeometry object
  std::optional<ShCoefficients> environment;  // replaces the flat ambient when set
};

// Milliseconds per stage of the last frame, from GPU timestamps (readback and
// conversion measured on the CPU).
struct StageTimings {
  double morph = 0, jaw = 0, stencils = 0, normals = 0, shadow = 0, raster = 0, readback = 0;
};

// AOV channel names in the frames render() returns.
const std::vector<std::string>& aov_channels();  // R G B A Z N.X N.Y N.Z albedo.R albedo.G albedo.B id

class HeadRenderer {
 public:
  HeadRenderer(const vk::Context& ctx, const head::HeadGeometry& head, const scene::RenderSettings& settings);
  ~HeadRenderer();
  HeadRenderer(const HeadRenderer&) = delete;
  HeadRenderer& operator=(const HeadRenderer&) = delete;

  Image render(const scene::Camera& camera, const Lighting& lighting, const scene::FaceState& face);
  const StageTimings& timings() const { return timings_; }

  // Benchmark floor: GPU milliseconds to raster the current refined triangles into the
  // beauty target with a constant-colour fragment shader (same size, same MSAA).
  double raster_floor_ms();

  // Runs the compute passes only and returns the refined positions (tests, exports).
  std::vector<glm::vec3> deform(const scene::FaceState& face);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StageTimings timings_;
};

}  // namespace speechface::render
