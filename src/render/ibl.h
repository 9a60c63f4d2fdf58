#pragma once
#include <array>
#include <glm/glm.hpp>

#include "asset/image.h"

namespace afterglow::render {

// Projects an equirect radiance map onto 9 spherical-harmonic coefficients (bands 0-2), the
// basis of Ramamoorthi & Hanrahan 2001, in the order L00, L1-1, L10, L11, L2-2, L2-1, L20, L21,
// L22 with (x, y, z) = world axes. `rotation` (radians) turns the map about +Y as the shader does.
std::array<glm::vec3, 9> projectSH(const Image& equirect, float rotation);

// Irradiance E(n) from those coefficients (the same formula as shaders/common/brdf.hlsli).
glm::vec3 shIrradiance(const std::array<glm::vec3, 9>& sh, glm::vec3 n);

// World direction of an equirect texel centre (inverse of the shader's equirectUV).
glm::vec3 equirectDirection(float u, float v, float rotation);

}  // namespace afterglow::render
