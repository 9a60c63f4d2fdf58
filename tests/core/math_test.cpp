#include "core/math.h"

#include <gtest/gtest.h>

using namespace afterglow;

TEST(Math, KnownPointProjectsToKnownPixel) {
    // Camera at the thesis's (0,0,-10) looking at the origin, 90° vertical FOV, square 100×100.
    glm::mat4 vp = perspectiveReversedZ(glm::radians(90.0f), 1.0f, 0.1f, 1000.0f) * viewMatrix({0, 0, -10}, {0, 0, 0});
    glm::vec3 c = projectToPixel(vp, {0, 0, 0}, 100, 100);
    EXPECT_NEAR(c.x, 50.0f, 1e-3);
    EXPECT_NEAR(c.y, 50.0f, 1e-3);
    // At distance 10 the half-height is 10: y = +5 is a quarter of the way down from the top
    // (Vulkan's y points down).
    glm::vec3 up = projectToPixel(vp, {0, 5, 0}, 100, 100);
    EXPECT_NEAR(up.y, 25.0f, 1e-3);
    // Looking along +Z in a right-handed world, +X is on the left of the screen.
    glm::vec3 x = projectToPixel(vp, {5, 0, 0}, 100, 100);
    EXPECT_NEAR(x.x, 25.0f, 1e-3);
}

TEST(Math, DepthIsReversed) {
    glm::mat4 p = perspectiveReversedZ(glm::radians(60.0f), 1.5f, 0.1f, 100.0f);
    auto depth = [&](float z) {
        glm::vec4 c = p * glm::vec4(0, 0, -z, 1);
        return c.z / c.w;
    };
    EXPECT_NEAR(depth(0.1f), 1.0f, 1e-5);
    EXPECT_NEAR(depth(100.0f), 0.0f, 1e-5);
    EXPECT_GT(depth(1.0f), depth(2.0f));
}

TEST(Math, ModelMatrixScalesThenRotatesThenTranslates) {
    glm::mat4 m = modelMatrix({1, 2, 3}, {0, 90, 0}, {2, 2, 2});
    glm::vec3 p = glm::vec3(m * glm::vec4(1, 0, 0, 1));
    // scale → (2,0,0); yaw 90° about +Y → (0,0,-2); translate → (1,2,1)
    EXPECT_NEAR(p.x, 1.0f, 1e-5);
    EXPECT_NEAR(p.y, 2.0f, 1e-5);
    EXPECT_NEAR(p.z, 1.0f, 1e-5);
}

TEST(Math, NormalsUseInverseTranspose) {
    // Non-uniform scale: a 45° normal must tilt the other way from the positions.
    glm::mat4 m = modelMatrix({0, 0, 0}, {0, 0, 0}, {4, 1, 1});
    glm::vec3 n = glm::normalize(normalMatrix(m) * glm::normalize(glm::vec3(1, 1, 0)));
    glm::vec3 tangent = glm::vec3(m * glm::vec4(1, -1, 0, 0));
    EXPECT_NEAR(glm::dot(n, tangent), 0.0f, 1e-5) << "normal stays perpendicular to the surface";
}

TEST(Math, YawPitchMatchesThesisCamera) {
    glm::vec3 d = directionFromYawPitch(0, 0);
    EXPECT_NEAR(d.z, 1.0f, 1e-6);
    EXPECT_NEAR(directionFromYawPitch(0, 89).y, std::sin(glm::radians(89.0f)), 1e-6);
}
