#include "app/camera_control.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math.h"

namespace afterglow::view {

CameraControl::CameraControl(const Camera& c) : base_(c), pos_(c.position), target_(c.target) {
    glm::vec3 d = glm::normalize(c.target - c.position);
    yaw_ = glm::degrees(std::atan2(d.x, d.z));
    pitch_ = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
    distance_ = glm::length(c.target - c.position);
}

glm::vec3 CameraControl::forward() const { return directionFromYawPitch(yaw_, pitch_); }

void CameraControl::setOrbit(bool orbit) {
    if (orbit && !orbit_) target_ = pos_ + forward() * distance_;
    orbit_ = orbit;
}

void CameraControl::frame(glm::vec3 lo, glm::vec3 hi) {
    target_ = (lo + hi) * 0.5f;
    float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
    distance_ = radius / std::sin(glm::radians(base_.fov * 0.5f));
    orbit_ = true;
    pos_ = target_ - forward() * distance_;
}

void CameraControl::update(const CameraInput& in, float dt) {
    if (in.wheel != 0.0f) speed = std::clamp(speed * std::pow(1.2f, in.wheel), 0.05f, 500.0f);
    // Looking along +Z, screen right is -X (right-handed, math.h), toward smaller yaw.
    yaw_ -= in.mouse.x * mouseDegreesPerPixel;
    pitch_ = std::clamp(pitch_ - in.mouse.y * mouseDegreesPerPixel, -89.0f, 89.0f);
    float v = speed * (in.fast ? 4.0f : 1.0f) * dt;
    glm::vec3 f = forward();
    // Right-handed, +Y up: the camera's right is forward × up.
    glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
    if (orbit_) {
        if (in.forward) distance_ = std::max(0.05f, distance_ - v);
        if (in.back) distance_ += v;
        pos_ = target_ - f * distance_;
        return;
    }
    glm::vec3 move(0.0f);
    if (in.forward) move += f;
    if (in.back) move -= f;
    if (in.right) move += right;
    if (in.left) move -= right;
    if (in.up) move.y += 1.0f;
    if (in.down) move.y -= 1.0f;
    if (glm::dot(move, move) > 0) pos_ += glm::normalize(move) * v;
}

namespace {

struct Box {
    glm::vec3 lo{1e30f}, hi{-1e30f};
    void add(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void add(const Box& b) { add(b.lo), add(b.hi); }
    bool empty() const { return lo.x > hi.x; }
    float horizontal() const { return glm::length(glm::vec2(hi.x - lo.x, hi.z - lo.z)); }
};

}  // namespace

void framingBounds(const Scene& scene, glm::vec3& lo, glm::vec3& hi) {
    std::vector<Box> boxes;
    Box all, objects;
    for (const Instance& inst : scene.instances) {
        Box b;
        for (const Vertex& v : scene.meshes[inst.mesh].vertices) b.add(glm::vec3(inst.transform * glm::vec4(v.position, 1)));
        boxes.push_back(b);
        all.add(b);
    }
    for (const Box& b : boxes) {
        bool flat = b.hi.y - b.lo.y <= 0.02f * b.horizontal();
        if (!(flat && b.horizontal() >= 0.5f * all.horizontal())) objects.add(b);
    }
    const Box& use = objects.empty() ? all : objects;
    lo = use.empty() ? glm::vec3(0) : use.lo;
    hi = use.empty() ? glm::vec3(0) : use.hi;
}

Camera CameraControl::camera() const {
    Camera c = base_;
    c.position = pos_;
    c.target = orbit_ ? target_ : pos_ + forward();
    return c;
}

}  // namespace afterglow::view
