#include "render/camera_metadata.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace speechface::render {

CameraMetadata camera_metadata(const scene::Camera& camera, int width, int height) {
  CameraMetadata m;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  m.world_to_camera = glm::lookAtRH(camera.position, camera.target, camera.up);
  // The renderer's projection without Vulkan's y flip and with OpenGL's z in [-1, 1]: the
  // convention NDC consumers expect; x and y are the same as what the rasteriser draws.
  const glm::mat4 proj = glm::perspectiveRH_NO(glm::radians(camera.fov_y_degrees), aspect, camera.near_clip,
                                               camera.far_clip);
  m.world_to_ndc = proj * m.world_to_camera;
  constexpr float kSensorHeightMm = 24.0f;
  m.aperture_mm[1] = kSensorHeightMm;
  m.aperture_mm[0] = kSensorHeightMm * aspect;
  m.focal_length_mm = 0.5f * kSensorHeightMm / std::tan(0.5f * glm::radians(camera.fov_y_degrees));
  return m;
}

std::array<float, 16> exr_matrix(const glm::mat4& c) {
  // glm: c[col][row], p' = M p. OpenEXR: m[row][col], p' = p M, i.e. M_exr = M^T, stored row-major.
  std::array<float, 16> out{};
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) out[static_cast<std::size_t>(r * 4 + col)] = c[r][col];
  return out;
}

}  // namespace speechface::render
