// Image-based ambient light from a lat-long environment map: its radiance projected
// onto 9 spherical-harmonic coefficients (Ramamoorthi & Hanrahan 2001), from which the
// shader evaluates diffuse irradiance per normal. Cheap, smooth and deterministic.
#pragma once
#include <glm/glm.hpp>

#include <array>
#include <filesystem>

#include "render/exr.h"

namespace speechface::render {

using ShCoefficients = std::array<glm::vec3, 9>;

// Lat-long convention: column u = 0.5 + atan2(x, -z) / 2pi, row v = acos(y) / pi (row 0
// looks up, +y); the centre column looks along -z. Needs R, G, B channels.
ShCoefficients project_environment(const Image& latlong, float intensity = 1.0f);
ShCoefficients load_environment(const std::filesystem::path& path, float intensity = 1.0f);

// Irradiance E(n) from the coefficients (what the shader computes), for tests.
glm::vec3 sh_irradiance(const ShCoefficients& sh, glm::vec3 n);

}  // namespace speechface::render
