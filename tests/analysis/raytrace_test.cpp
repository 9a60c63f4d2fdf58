// The ray-traced reflection reference against geometry worked out by hand: a mirror floor under a
// coloured emissive quad reflects the quad exactly where the mirror image of the quad projects,
// the sky elsewhere, and also what lies behind the camera (which SSR cannot see).
#include "analysis/raytrace.h"

#include <gtest/gtest.h>

#include "core/math.h"

using namespace afterglow;

namespace {

Scene mirrorScene(glm::vec3 quadPos, float quadRotX) {
    Json doc = {
        {"models",
         {{{"shape", "plane"}, {"scale", 40.0}, {"material", {{"base_color", {0, 0, 0}}, {"roughness", 0.0}, {"reflectivity", 1.0}}}},
          {{"shape", "plane"},
           {"position", {quadPos.x, quadPos.y, quadPos.z}},
           {"rotation", {quadRotX, 0, 0}},
           {"scale", 1.0},
           {"material", {{"base_color", {0, 0, 0}}, {"emissive", {0.9, 0.2, 0.1}}, {"double_sided", true}}}}}},
        {"environment", {{"color", {0.1, 0.2, 0.4}}, {"ibl", false}}},
        {"render", {{"ambient", 0.0}}},
        {"camera", {{"position", {0, 1.5, -5}}, {"target", {0, 0.5, 0}}, {"fov", 50.0}}}};
    return parseScene(doc, "");
}

glm::vec3 at(const analysis::ReflectionReference& r, glm::vec3 px) {
    const float* p = &r.reflection.f32[(size_t(int(px.y)) * r.reflection.width + size_t(int(px.x))) * 4];
    return {p[0], p[1], p[2]};
}

}  // namespace

TEST(RayTrace, MirrorFloorReflectsTheQuadWhereItsMirrorImageProjects) {
    const int W = 96, H = 64;
    Scene s = mirrorScene({0, 1.0f, 1.0f}, -90.0f);  // quad standing upright, facing -Z (the camera)
    analysis::ReflectionReference r = analysis::traceReflections(s, s.camera, W, H);
    glm::mat4 vp = perspectiveReversedZ(glm::radians(50.0f), float(W) / H, 0.1f, 1000.0f) * viewMatrix(s.camera.position, s.camera.target);
    // The quad's centre mirrored in y = 0.
    glm::vec3 mirrored = projectToPixel(vp, {0, -1.0f, 1.0f}, W, H);
    glm::vec3 c = at(r, mirrored);
    EXPECT_NEAR(c.r, 0.9f, 1e-3);
    EXPECT_NEAR(c.g, 0.2f, 1e-3);
    EXPECT_NEAR(c.b, 0.1f, 1e-3);
    // Beside the mirror image the floor reflects the sky.
    glm::vec3 side = at(r, projectToPixel(vp, {3.0f, -1.0f, 1.0f}, W, H));
    EXPECT_NEAR(side.b, 0.4f, 1e-3);
    EXPECT_NEAR(side.r, 0.1f, 1e-3);
    // Only the floor reflects; the quad (reflectivity 0) is not in the mask.
    glm::vec3 quad = projectToPixel(vp, {0, 1.0f, 1.0f}, W, H);
    EXPECT_EQ(r.reflectivity[size_t(int(quad.y)) * W + size_t(int(quad.x))], 0.0f);
    EXPECT_EQ(r.reflectivity[size_t(int(mirrored.y)) * W + size_t(int(mirrored.x))], 1.0f);
}

TEST(RayTrace, SeesWhatIsBehindTheCamera) {
    // A mirror wall in front of the camera (z = 2, facing it) reflects the view back past the
    // camera onto a quad behind it (z = -9): the reference shows the quad, which no screen-space
    // method could, since it is off screen.
    const int W = 64, H = 48;
    Json doc = {{"models",
                 {{{"shape", "plane"},
                   {"position", {0, 1, 2}},
                   {"rotation", {-90, 0, 0}},
                   {"scale", 20.0},
                   {"material", {{"base_color", {0, 0, 0}}, {"roughness", 0.0}, {"reflectivity", 1.0}}}},
                  {{"shape", "plane"},
                   {"position", {0, 1, -9}},
                   {"rotation", {90, 0, 0}},
                   {"scale", 2.0},
                   {"material", {{"base_color", {0, 0, 0}}, {"emissive", {0.9, 0.2, 0.1}}, {"double_sided", true}}}}}},
                {"environment", {{"color", {0.1, 0.2, 0.4}}, {"ibl", false}}},
                {"render", {{"ambient", 0.0}}},
                {"camera", {{"position", {0, 1, -5}}, {"target", {0, 1, 2}}, {"fov", 50.0}}}};
    Scene s = parseScene(doc, "");
    analysis::ReflectionReference r = analysis::traceReflections(s, s.camera, W, H);
    // The centre ray (0,0,1) hits the wall at (0,1,2) and returns along (0,0,-1) to (0,1,-9).
    glm::vec3 c = at(r, {float(W / 2), float(H / 2), 0});
    EXPECT_NEAR(c.r, 0.9f, 1e-3);
    EXPECT_NEAR(c.g, 0.2f, 1e-3);
    // Near the image corner the returning ray passes beside the 2×2 quad: the sky.
    glm::vec3 sky = at(r, {1.0f, 1.0f, 0});
    EXPECT_NEAR(sky.b, 0.4f, 1e-3);
}
