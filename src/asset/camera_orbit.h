#pragma once
// A camera turned about its target's vertical axis: the study's extra cameras and its temporal
// and lens parts, and the bench's --orbit, all move the scene's camera this way.
#include <glm/gtc/matrix_transform.hpp>

#include "asset/scene.h"

namespace afterglow {

inline Camera orbitedCamera(const Camera& c, float degrees) {
    Camera o = c;
    glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(degrees), {0, 1, 0});
    o.position = c.target + glm::vec3(turn * glm::vec4(c.position - c.target, 0.0f));
    return o;
}

}  // namespace afterglow
