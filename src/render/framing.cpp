#include "render/framing.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "scene/materials.h"

namespace speechface::render {

scene::Camera portrait_camera(const head::HeadGeometry& head, int width, int height, float fov_y_degrees) {
  if (head.base.empty()) throw Error("render: the head has no vertices to frame");
  if (width <= 0 || height <= 0) throw Error("render: the image must have a size to frame the head in");
  glm::vec3 lo = head.base.front(), hi = head.base.front();
  for (const glm::vec3& p : head.base) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  // The eye line: the mean of the eyes' centres, else 60 % up the head at its front.
  glm::vec3 eye{0.0f};
  int eyes = 0;
  for (size_t i = 0; i < head.objects.size() && i < head.object_centre.size(); ++i)
    if (scene::material_key(head.objects[i]) == "eyes") {  // not the brows or lashes
      eye += head.object_centre[i];
      ++eyes;
    }
  eye = eyes > 0 ? eye / static_cast<float>(eyes) : glm::vec3(0.0f, lo.y + 0.6f * (hi.y - lo.y), hi.z);
  const float eye_y = std::clamp(eye.y, lo.y, hi.y), eye_z = std::clamp(eye.z, lo.z, hi.z);

  // The camera sits at z = zc on the axis x = cx, looking along -z with t = tan(fov / 2).
  // A point p lands at NDC y = (p.y - cy) / ((zc - p.z) t). The eye line at +1/3 (a third
  // from the top) fixes cy = ey - (zc - ez) t / 3; each vertex inside the 5 % margin at
  // the top, the bottom and the sides is then a lower bound on zc, linear in p: the
  // nearest camera that satisfies them all, exactly, perspective included.
  constexpr float kMargin = 0.95f, kEye = 1.0f / 3.0f;
  const float t = std::tan(0.5f * fov_y_degrees * 3.14159265f / 180.0f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float centre_x = 0.5f * (lo.x + hi.x);
  float zc = hi.z + 1e-3f;
  for (const glm::vec3& p : head.base) {
    zc = std::max(zc, (p.y - eye_y - eye_z * t * kEye + kMargin * p.z * t) / (t * (kMargin - kEye)));
    zc = std::max(zc, (eye_y - p.y + eye_z * t * kEye + kMargin * p.z * t) / (t * (kMargin + kEye)));
    zc = std::max(zc, p.z + std::abs(p.x - centre_x) / (kMargin * t * aspect));
  }
  const float centre_y = eye_y - (zc - eye_z) * t * kEye;
  const float distance = zc - hi.z;

  scene::Camera c;
  c.fov_y_degrees = fov_y_degrees;
  c.position = {centre_x, centre_y, zc};
  c.target = {centre_x, centre_y, hi.z};
  c.up = {0.0f, 1.0f, 0.0f};
  c.near_clip = std::max(1e-3f, 0.1f * distance);
  c.far_clip = zc - lo.z + distance;
  return c;
}

}  // namespace speechface::render
