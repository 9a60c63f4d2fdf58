#pragma once
// The viewer's camera: free-fly as in the thesis (WASD along the view, Q/E down/up, mouse look with
// pitch clamped to ±89°, Shift faster, wheel changes speed), or orbit about a target; moves are
// per second, so frame-rate independent.
#include <glm/glm.hpp>

#include "asset/scene.h"

namespace afterglow::view {

struct CameraInput {
    bool forward = false, back = false, left = false, right = false, up = false, down = false, fast = false;
    glm::vec2 mouse{0.0f};  // pixels moved while looking (captured cursor or orbit drag)
    float wheel = 0.0f;     // notches
};

class CameraControl {
public:
    explicit CameraControl(const Camera& c);
    void update(const CameraInput& in, float dt);
    Camera camera() const;
    void setOrbit(bool orbit);
    bool orbit() const { return orbit_; }
    // Orbit mode about the centre of the bounds, at a distance that fits them in view.
    void frame(glm::vec3 lo, glm::vec3 hi);
    float speed = 3.0f;  // units per second (the thesis: 0.01 units/ms = 10 units/s)
    float mouseDegreesPerPixel = 0.15f;

    glm::vec3 position() const { return pos_; }
    float yaw() const { return yaw_; }
    float pitch() const { return pitch_; }

private:
    glm::vec3 forward() const;
    Camera base_;
    glm::vec3 pos_, target_;
    float yaw_ = 0, pitch_ = 0, distance_ = 10;
    bool orbit_ = false;
};

// What F frames: the scene's bounds without its ground (flat, horizontal instances at least half
// as wide as the whole scene), so the objects fill the view rather than the floor. Everything
// when nothing else is left.
void framingBounds(const Scene& scene, glm::vec3& lo, glm::vec3& hi);

}  // namespace afterglow::view
