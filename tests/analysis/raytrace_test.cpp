// The ray-traced reflection reference against geometry worked out by hand: a mirror floor under a
// coloured emissive quad reflects the quad exactly where the mirror image of the quad projects,
// the sky elsewhere, and also what lies behind the camera (which SSR cannot see). The ambient-
// occlusion reference against the closed form for a floor meeting a wall, and a lone plane.
#include "analysis/raytrace.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/math.h"
#include "support/ao_analytic.h"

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

// A mirror wall in front of the camera (z = 2, facing it) that reflects the view back past the
// camera onto an emissive quad behind it (z = -9), under a blue sky.
Scene quadBehindTheCamera() {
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
    return parseScene(doc, "");
}

glm::vec3 at(const Image& img, glm::vec3 px) {
    const float* p = &img.f32[(size_t(int(px.y)) * img.width + size_t(int(px.x))) * 4];
    return {p[0], p[1], p[2]};
}
glm::vec3 at(const analysis::ReflectionReference& r, glm::vec3 px) { return at(r.reflection, px); }

// A floor (y = 0, 40 wide) meeting a wall (z = kWallZ, facing the camera, 20 wide and 10 tall
// above the floor): for the radius used (2) and points within 1 of x = 0, both act as infinite.
constexpr float kWallZ = 2.0f, kRadius = 2.0f;

Scene floorScene(bool wall) {
    Json models = {{{"shape", "plane"}, {"scale", 40.0}}};
    if (wall) models.push_back({{"shape", "plane"}, {"position", {0, 0, kWallZ}}, {"rotation", {-90, 0, 0}}, {"scale", 20.0}});
    return parseScene(Json{{"models", models}}, "");
}

Camera camera(glm::vec3 position, glm::vec3 target, float fov) {
    Camera c;
    c.position = position, c.target = target, c.fov = fov;
    return c;
}

// Where the ray through pixel (x, y)'s centre meets the plane `axis` = `value`.
glm::vec3 pixelOnPlane(const Camera& cam, int w, int h, int x, int y, int axis, float value) {
    glm::mat4 vp = perspectiveReversedZ(glm::radians(cam.fov), float(w) / h, cam.zNear, cam.zFar) * viewMatrix(cam.position, cam.target);
    glm::vec4 p = glm::inverse(vp) * glm::vec4((x + 0.5f) / w * 2 - 1, (y + 0.5f) / h * 2 - 1, 0.5f, 1.0f);
    glm::vec3 d = glm::vec3(p) / p.w - cam.position;
    return cam.position + d * ((value - cam.position[axis]) / d[axis]);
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
    Scene s = quadBehindTheCamera();
    analysis::ReflectionReference r = analysis::traceReflections(s, s.camera, W, H);
    // The centre ray (0,0,1) hits the wall at (0,1,2) and returns along (0,0,-1) to (0,1,-9).
    glm::vec3 c = at(r, {float(W / 2), float(H / 2), 0});
    EXPECT_NEAR(c.r, 0.9f, 1e-3);
    EXPECT_NEAR(c.g, 0.2f, 1e-3);
    // Near the image corner the returning ray passes beside the 2×2 quad: the sky.
    glm::vec3 sky = at(r, {1.0f, 1.0f, 0});
    EXPECT_NEAR(sky.b, 0.4f, 1e-3);
}

TEST(RayTrace, ScreenSpaceBoundHasOnlyWhatTheCameraSees) {
    // The quad behind the camera (SeesWhatIsBehindTheCamera): the reference traced again shows
    // it, a perfect screen-space tracer shows the sky there. The quad standing on the mirror
    // floor in view: both show it.
    const int W = 64, H = 48;
    {
        Scene s = quadBehindTheCamera();
        analysis::ReflectionReference r = analysis::traceReflections(s, s.camera, W, H, true);
        glm::vec3 centre{float(W / 2), float(H / 2), 0};
        EXPECT_NEAR(at(r.secondDraw, centre).r, 0.9f, 1e-3);
        EXPECT_NEAR(at(r.screenSpaceBound, centre).r, 0.1f, 1e-3);
        EXPECT_NEAR(at(r.screenSpaceBound, centre).b, 0.4f, 1e-3);
    }
    Scene s = mirrorScene({0, 1.0f, 1.0f}, -90.0f);
    analysis::ReflectionReference r = analysis::traceReflections(s, s.camera, W, H, true);
    glm::mat4 vp = perspectiveReversedZ(glm::radians(50.0f), float(W) / H, 0.1f, 1000.0f) * viewMatrix(s.camera.position, s.camera.target);
    glm::vec3 mirrored = projectToPixel(vp, {0, -1.0f, 1.0f}, W, H);
    EXPECT_NEAR(at(r.screenSpaceBound, mirrored).r, 0.9f, 1e-3);
    EXPECT_NEAR(at(r.screenSpaceBound, mirrored).g, 0.2f, 1e-3);
    EXPECT_TRUE(r.screenSpaceBound.f32.size() == r.reflection.f32.size() && r.secondDraw.f32.size() == r.reflection.f32.size());
}

TEST(RayTracedAmbientOcclusion, FloorBesideAWallMatchesTheClosedForm) {
    // Measured with 1024 rays: at most 0.0025 off per pixel, 0.0006 for a mean of 5 pixels.
    const int W = 64, H = 48, rays = 1024;
    const double pixelTolerance = 0.006, meanTolerance = 0.003;
    Camera cam = camera({0, 4.5f, -2.5f}, {0, 0.8f, 1.0f}, 40.0f);
    Scene s = floorScene(true);
    analysis::AmbientOcclusionReference ao = analysis::traceAmbientOcclusion(s, cam, W, H, kRadius, rays);
    glm::mat4 vp = perspectiveReversedZ(glm::radians(cam.fov), float(W) / H, cam.zNear, cam.zFar) * viewMatrix(cam.position, cam.target);
    // Floor points at d / R from 0 (just off the crease) to past R, and wall points at heights
    // h / R (the same configuration turned over: a wall point at height h sees the floor as a
    // wall at distance h). Each is checked at 5 pixels of a row, which runs along the crease,
    // at the distance (or height) where each pixel's own centre ray lands.
    for (bool onWall : {false, true})
        for (float a : {0.02f, 0.1f, 0.25f, 0.5f, 0.8f, 1.2f}) {
            if (onWall && a > 1.0f) continue;  // off screen
            const char* where = onWall ? "wall" : "floor";
            glm::vec3 target = onWall ? glm::vec3(0, a * kRadius, kWallZ) : glm::vec3(0, 0, kWallZ - a * kRadius);
            glm::vec3 px = projectToPixel(vp, target, W, H);
            int y = int(px.y);
            double measured = 0, expected = 0;
            for (int x = int(px.x) - 2; x <= int(px.x) + 2; ++x) {
                glm::vec3 p = onWall ? pixelOnPlane(cam, W, H, x, y, 2, kWallZ) : pixelOnPlane(cam, W, H, x, y, 1, 0.0f);
                double d = onWall ? p.y : kWallZ - p.z;
                ASSERT_GT(d, 0.0) << "the pixel must see the " << where << ", off the crease";
                ASSERT_EQ(ao.coverage[size_t(y) * W + x], 1.0f);
                float v = ao.visibility[size_t(y) * W + x];
                EXPECT_NEAR(v, test::wallVisibility(d, kRadius), pixelTolerance) << where << " at " << d << ", pixel " << x << "," << y;
                measured += v / 5.0;
                expected += test::wallVisibility(d, kRadius) / 5.0;
            }
            EXPECT_NEAR(measured, expected, meanTolerance) << where << " at " << a << " R";
        }
}

TEST(RayTracedAmbientOcclusion, AnOpenPlaneIsUnoccludedEvenAtGrazingAngles) {
    // The floor from above, then from 5 cm over it looking at the horizon, where the camera
    // rays graze it and their hit points carry the most rounding error; then planes turned
    // every way, away from the origin.
    struct View {
        Camera cam;
        Json model;
    };
    const glm::vec3 far(3000, 3000, 3000), farNormal = glm::mat3(modelMatrix({}, {40, 0, 30}, glm::vec3(1))) * glm::vec3(0, 1, 0);
    const View views[] = {
        {camera({0, 3, -5}, {0, 0, 0}, 50), {{"shape", "plane"}, {"scale", 40.0}}},
        {camera({0, 0.05f, -19}, {0, 0.05f, 20}, 50), {{"shape", "plane"}, {"scale", 40.0}}},
        {camera({20, 12, 30}, {23, 9, 37}, 50),
         {{"shape", "plane"}, {"position", {23, 9, 37}}, {"rotation", {35, 50, 20}}, {"scale", 30.0}}},
        // Close to a plane far from the origin: the rounding of the hit point's large
        // coordinates, not the short camera ray, sets how far off the surface a ray must start.
        {camera(far + 1.0f * farNormal + glm::vec3(0.3f, 0, 0), far, 50),
         {{"shape", "plane"}, {"position", {far.x, far.y, far.z}}, {"rotation", {40, 0, 30}}, {"scale", 40.0}}},
    };
    for (const View& v : views) {
        Json doc = {{"models", {v.model}}};
        Scene s = parseScene(doc, "");
        analysis::AmbientOcclusionReference ao = analysis::traceAmbientOcclusion(s, v.cam, 64, 48, 5.0f, 64);
        int covered = 0;
        for (size_t i = 0; i < ao.visibility.size(); ++i)
            if (ao.coverage[i] == 1.0f) {
                ++covered;
                EXPECT_EQ(ao.visibility[i], 1.0f) << "pixel " << i;
            }
        EXPECT_GT(covered, 64 * 48 / 4);
    }
}

TEST(RayTracedAmbientOcclusion, SkyPixelsAreUncoveredAndVisible) {
    // Level with the floor's middle: the top half of the image is sky, the bottom half floor.
    const int W = 64, H = 48;
    Camera cam = camera({0, 1, -5}, {0, 1, 0}, 50);
    Scene s = floorScene(false);
    analysis::AmbientOcclusionReference ao = analysis::traceAmbientOcclusion(s, cam, W, H, 1.0f, 16);
    ASSERT_EQ(ao.width, W);
    ASSERT_EQ(ao.height, H);
    ASSERT_EQ(ao.visibility.size(), size_t(W * H));
    ASSERT_EQ(ao.coverage.size(), size_t(W * H));
    for (int x = 0; x < W; ++x) {
        EXPECT_EQ(ao.coverage[size_t(x)], 0.0f);  // top row
        EXPECT_EQ(ao.visibility[size_t(x)], 1.0f);
        EXPECT_EQ(ao.coverage[size_t(H - 1) * W + x], 1.0f);  // bottom row
    }
    int sky = 0;
    for (size_t i = 0; i < ao.coverage.size(); ++i)
        if (ao.coverage[i] == 0.0f) {
            ++sky;
            EXPECT_EQ(ao.visibility[i], 1.0f);
        } else {
            EXPECT_EQ(ao.coverage[i], 1.0f);
        }
    EXPECT_GT(sky, W * H / 3);
}

TEST(RayTracedAmbientOcclusion, IsDeterministic) {
    Camera cam = camera({0, 4.5f, -2.5f}, {0, 0.8f, 1.0f}, 40.0f);
    Scene s = floorScene(true);
    analysis::AmbientOcclusionReference a = analysis::traceAmbientOcclusion(s, cam, 32, 24, kRadius, 64);
    analysis::AmbientOcclusionReference b = analysis::traceAmbientOcclusion(s, cam, 32, 24, kRadius, 64);
    EXPECT_EQ(a.visibility, b.visibility);
    EXPECT_EQ(a.coverage, b.coverage);
}

TEST(RayTracedAmbientOcclusion, RefusesBadParameters) {
    Camera cam = camera({0, 1, -5}, {0, 0, 0}, 50);
    Scene s = floorScene(false);
    auto refuses = [&](int w, int h, float radius, int rays, const char* parameter) {
        try {
            analysis::traceAmbientOcclusion(s, cam, w, h, radius, rays);
            ADD_FAILURE() << "accepted " << parameter;
        } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find(parameter), std::string::npos) << e.what(); }
    };
    refuses(8, 8, 0.0f, 4, "radius");
    refuses(8, 8, -1.0f, 4, "radius");
    refuses(8, 8, NAN, 4, "radius");
    refuses(8, 8, INFINITY, 4, "radius");
    refuses(8, 8, 1.0f, 0, "raysPerPixel");
    refuses(8, 8, 1.0f, 65537, "raysPerPixel");
    refuses(0, 8, 1.0f, 4, "width");
    refuses(8, 0, 1.0f, 4, "height");
    EXPECT_NO_THROW(analysis::traceAmbientOcclusion(s, cam, 1, 1, 1.0f, 65536));
}
