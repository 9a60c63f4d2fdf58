#pragma once
// Math conventions, in one place:
//  - world and view space are right-handed; the camera looks down -Z in view space;
//  - clip space is Vulkan's: x right, y DOWN, depth in [0,1];
//  - depth is reversed: the near plane maps to 1, the far plane to 0 (better float precision);
//  - pixel (0,0) is the top-left corner; pixel centres are at +0.5.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace afterglow {

// Perspective projection for Vulkan with reversed Z. fovY in radians.
inline glm::mat4 perspectiveReversedZ(float fovY, float aspect, float zNear, float zFar) {
    // glm's zero-to-one RH projection with near and far swapped gives depth 1 at near, 0 at far.
    glm::mat4 p = glm::perspectiveRH_ZO(fovY, aspect, zFar, zNear);
    p[1][1] *= -1.0f;  // Vulkan's clip y points down
    return p;
}

// Orthographic projection (for shadow maps), Vulkan clip conventions, reversed Z.
inline glm::mat4 orthoReversedZ(float l, float r, float b, float t, float zNear, float zFar) {
    glm::mat4 p = glm::orthoRH_ZO(l, r, b, t, zFar, zNear);
    p[1][1] *= -1.0f;
    return p;
}

// Model matrix T·R·S (the order matters: scale first, then rotate, then translate).
// rotationDegrees are applied as yaw (Y), then pitch (X), then roll (Z).
inline glm::mat4 modelMatrix(glm::vec3 t, glm::vec3 rotationDegrees, glm::vec3 s) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    m = glm::rotate(m, glm::radians(rotationDegrees.y), {0, 1, 0});
    m = glm::rotate(m, glm::radians(rotationDegrees.x), {1, 0, 0});
    m = glm::rotate(m, glm::radians(rotationDegrees.z), {0, 0, 1});
    return glm::scale(m, s);
}

// Normals transform by the inverse transpose of the upper 3×3 (the thesis omitted this).
inline glm::mat3 normalMatrix(const glm::mat4& m) { return glm::transpose(glm::inverse(glm::mat3(m))); }

// Where a world-space point lands on screen, in pixels (top-left origin), and its depth.
inline glm::vec3 projectToPixel(const glm::mat4& viewProj, glm::vec3 p, int width, int height) {
    glm::vec4 c = viewProj * glm::vec4(p, 1.0f);
    glm::vec3 ndc = glm::vec3(c) / c.w;
    return {(ndc.x * 0.5f + 0.5f) * float(width), (ndc.y * 0.5f + 0.5f) * float(height), ndc.z};
}

// Camera looking from `eye` at `target` (world up +Y).
inline glm::mat4 viewMatrix(glm::vec3 eye, glm::vec3 target) {
    glm::vec3 up = {0, 1, 0};
    if (glm::abs(glm::dot(glm::normalize(target - eye), up)) > 0.999f) up = {0, 0, 1};
    return glm::lookAtRH(eye, target, up);
}

// Direction from yaw/pitch in degrees: yaw 0, pitch 0 looks along +Z (the thesis's camera at
// (0,0,-10) looks at the origin); positive yaw turns toward +X, positive pitch looks up.
inline glm::vec3 directionFromYawPitch(float yawDeg, float pitchDeg) {
    float y = glm::radians(yawDeg), p = glm::radians(pitchDeg);
    return {glm::sin(y) * glm::cos(p), glm::sin(p), glm::cos(y) * glm::cos(p)};
}

}  // namespace afterglow
