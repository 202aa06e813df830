// Renders frames of a deformable head on the GPU, in the order the product defines:
// morph (compute) -> jaw (compute) -> OpenSubdiv stencils (compute) -> per-triangle
// set-up and normals (compute) -> shadow map -> visibility (raster, MSAA: each sample keeps its
// triangle) -> shading (compute: each visible triangle shaded once per pixel, every AOV
// written in the frame's final layout) -> readback (one copy).
// GPU buffers are created once per head; a frame uploads only its weights.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <optional>

#include "render/aov_layout.h"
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

// Milliseconds per stage of the last frame, from GPU timestamps (the readback's copy
// measured on the CPU). `normals` is the per-triangle set-up (normals, barycentric planes,
// screen tiles) and the vertex normals, `raster` the visibility pass, `shade` the tile
// lists and the shading pass.
struct StageTimings {
  double morph = 0, jaw = 0, stencils = 0, normals = 0, shadow = 0, raster = 0, shade = 0, readback = 0;
};

class HeadRenderer {
 public:
  // `aovs`: the groups every frame carries, in this order (render/aov_layout.h).
  HeadRenderer(const vk::Context& ctx, const head::HeadGeometry& head, const scene::RenderSettings& settings,
               const std::vector<std::string>& aovs = default_aovs());
  ~HeadRenderer();
  HeadRenderer(const HeadRenderer&) = delete;
  HeadRenderer& operator=(const HeadRenderer&) = delete;

  // `previous`: the face one frame earlier, for the motion AOV (none: no motion).
  // `storage`: a finished frame's pixels to fill instead of fresh memory (FrameWriter::recycled_pixels).
  Image render(const scene::Camera& camera, const Lighting& lighting, const scene::FaceState& face,
               const scene::FaceState* previous = nullptr, std::vector<float> storage = {});
  const AovLayout& layout() const;
  const StageTimings& timings() const { return timings_; }

  // Benchmark floor: GPU milliseconds to raster the current refined triangles (the head's
  // own index buffer, positions only: floor.vert) into an RGBA16F target with a
  // constant-colour fragment shader (same size, same MSAA).
  double raster_floor_ms();

  // Runs the compute passes only and returns the refined positions (tests, exports).
  std::vector<glm::vec3> deform(const scene::FaceState& face);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StageTimings timings_;
};

}  // namespace speechface::render
