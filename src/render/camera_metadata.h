// The camera as compositors read it from an EXR header (issue 18): OpenEXR's standard
// attributes worldToCamera and worldToNDC (Imath M44f, row vectors: p' = p M) plus the lens,
// so a 3-D comp (Nuke, Blender) lines up with the render.
//   camera space: right-handed, x right, y up, the camera looking along -z (glm::lookAtRH);
//   NDC: x and y in [-1, 1] across the image after division by w, y up, so
//        pixel x = (ndc.x + 1) / 2 * width, pixel y = (1 - ndc.y) / 2 * height.
#pragma once
#include <array>
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace speechface::render {

struct CameraMetadata {
  glm::mat4 world_to_camera{1.0f}, world_to_ndc{1.0f};  // column vectors, as glm has them
  float focal_length_mm = 0;   // for a 24 mm high sensor (the scene's vertical field of view)
  float aperture_mm[2] = {0, 0};  // horizontal, vertical film back, mm
};

CameraMetadata camera_metadata(const scene::Camera& camera, int width, int height);

// A matrix in OpenEXR's layout: row-vector convention, row-major (the transpose of glm's).
std::array<float, 16> exr_matrix(const glm::mat4& column_major);

}  // namespace speechface::render
