#include "render/environment.h"

#include <cmath>

#include "core/error.h"

namespace speechface::render {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::array<double, 9> sh_basis(const glm::dvec3& d) {
  return {0.282095,
          0.488603 * d.y,
          0.488603 * d.z,
          0.488603 * d.x,
          1.092548 * d.x * d.y,
          1.092548 * d.y * d.z,
          0.315392 * (3.0 * d.z * d.z - 1.0),
          1.092548 * d.x * d.z,
          0.546274 * (d.x * d.x - d.y * d.y)};
}
}  // namespace

ShCoefficients project_environment(const Image& img, float intensity) {
  const int r = img.channel_index("R"), g = img.channel_index("G"), b = img.channel_index("B");
  if (r < 0 || g < 0 || b < 0) throw Error("environment map: needs R, G and B channels");
  std::array<glm::dvec3, 9> acc{};
  for (int y = 0; y < img.height; ++y) {
    const double theta = kPi * (y + 0.5) / img.height;
    // Solid angle of one texel: rows near the poles cover less of the sphere.
    const double d_omega = (2.0 * kPi / img.width) * (kPi / img.height) * std::sin(theta);
    for (int x = 0; x < img.width; ++x) {
      const double phi = 2.0 * kPi * ((x + 0.5) / img.width - 0.5);
      const glm::dvec3 dir(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const glm::dvec3 radiance(img.at(x, y, r), img.at(x, y, g), img.at(x, y, b));
      const std::array<double, 9> basis = sh_basis(dir);
      for (int k = 0; k < 9; ++k) acc[k] += radiance * basis[k] * d_omega;
    }
  }
  ShCoefficients out;
  for (int k = 0; k < 9; ++k) out[k] = glm::vec3(acc[k] * static_cast<double>(intensity));
  return out;
}

ShCoefficients load_environment(const std::filesystem::path& path, float intensity) {
  try {
    return project_environment(read_image(path), intensity);
  } catch (const Error& e) {  // read_image's message names the file already
    throw Error(std::string("the environment map: ") + e.what());
  }
}

glm::vec3 sh_irradiance(const ShCoefficients& sh, glm::vec3 n) {
  // Convolution with the clamped cosine: A0 = pi, A1 = 2pi/3, A2 = pi/4.
  const std::array<double, 9> basis = sh_basis(glm::dvec3(n));
  const double a[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  glm::dvec3 e(0.0);
  for (int k = 0; k < 9; ++k) e += glm::dvec3(sh[k]) * (a[k] * basis[k]);
  return glm::vec3(e);
}

}  // namespace speechface::render
