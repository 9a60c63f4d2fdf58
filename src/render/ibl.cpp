#include "render/ibl.h"

#include <glm/gtc/constants.hpp>

namespace afterglow::render {

glm::vec3 equirectDirection(float u, float v, float rotation) {
    float phi = (u - 0.5f) * glm::two_pi<float>() - rotation;
    float theta = v * glm::pi<float>();
    // equirectUV: phi = atan2(d.x, -d.z)
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

std::array<glm::vec3, 9> projectSH(const Image& img, float rotation) {
    std::array<glm::vec3, 9> sh{};
    if (img.empty() || img.type != Image::Type::F32) return sh;
    // Every texel would be exact; a stride keeps large maps fast, and irradiance is smooth.
    int step = std::max(1, img.width / 256);
    double weightSum = 0.0;
    for (int y = 0; y < img.height; y += step)
        for (int x = 0; x < img.width; x += step) {
            float u = (x + 0.5f) / img.width, v = (y + 0.5f) / img.height;
            glm::vec3 d = equirectDirection(u, v, rotation);
            // solid angle of the texel block: sin(theta) dtheta dphi
            float w = std::sin(v * glm::pi<float>());
            const float* p = &img.f32[(size_t(y) * img.width + x) * 4];
            glm::vec3 c(p[0], p[1], p[2]);
            float basis[9] = {0.282095f,
                              0.488603f * d.y,
                              0.488603f * d.z,
                              0.488603f * d.x,
                              1.092548f * d.x * d.y,
                              1.092548f * d.y * d.z,
                              0.315392f * (3.0f * d.z * d.z - 1.0f),
                              1.092548f * d.x * d.z,
                              0.546274f * (d.x * d.x - d.y * d.y)};
            for (int i = 0; i < 9; ++i) sh[size_t(i)] += c * (basis[i] * w);
            weightSum += w;
        }
    // Normalise so the weights integrate to 4π over the sphere.
    float norm = float(4.0 * glm::pi<double>() / weightSum);
    for (auto& c : sh) c *= norm;
    return sh;
}

glm::vec3 shIrradiance(const std::array<glm::vec3, 9>& sh, glm::vec3 n) {
    const float c1 = 0.429043f, c2 = 0.511664f, c3 = 0.743125f, c4 = 0.886227f, c5 = 0.247708f;
    glm::vec3 e = c4 * sh[0] + 2.0f * c2 * (sh[3] * n.x + sh[1] * n.y + sh[2] * n.z) + c3 * sh[6] * n.z * n.z - c5 * sh[6] +
                  2.0f * c1 * (sh[4] * n.x * n.y + sh[7] * n.x * n.z + sh[5] * n.y * n.z) + c1 * sh[8] * (n.x * n.x - n.y * n.y);
    return glm::max(e, glm::vec3(0.0f));
}

}  // namespace afterglow::render
