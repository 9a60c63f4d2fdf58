// Motion vectors: the velocity the scene passes write matches the motion worked out from the
// geometry (ray through the pixel, hit on a known box, projected with the previous frame's
// camera and transform) within 0.1 pixel, for camera and object motion, with the projection's
// jitter removed, without anti-aliasing and with MSAA and SSAA; the sky moves with the camera's
// rotation only.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>
#include <tuple>

#include "core/math.h"
#include "render/renderer.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

class MotionVectors : public test::GpuTest {};

constexpr uint32_t kW = 64, kH = 36;

// One box (the unit box scaled by `size`) in front of a uniform sky, emissive.
Scene boxScene(const std::string& aa, glm::vec3 size) {
    Json doc = {{"models", {{{"shape", "box"}, {"scale", {size.x, size.y, size.z}}, {"material", {{"emissive", {1, 1, 1}}}}}}},
                {"environment", {{"color", {0.1, 0.2, 0.4}}, {"ibl", false}}},
                {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
                {"render", {{"aa", aa}, {"msaa_samples", 4}, {"ssaa_factor", 2}}}};
    return parseScene(doc, {});
}

// One frame's camera, jitter (pixels) and the box's transform.
struct View {
    Camera camera;
    glm::mat4 model{1.0f};
    glm::vec2 jitter{0.0f};
};
View still(const Scene& s) { return {s.camera, s.instances[0].transform, {0.0f, 0.0f}}; }

glm::mat4 projection(const Camera& c) { return perspectiveReversedZ(glm::radians(c.fov), float(kW) / float(kH), c.zNear, c.zFar); }
glm::mat4 jittered(const View& v) {
    return glm::translate(glm::mat4(1.0f), glm::vec3(2.0f * v.jitter / glm::vec2(kW, kH), 0.0f)) * projection(v.camera);
}
glm::mat4 viewOf(const Camera& c) { return viewMatrix(c.position, c.target); }
glm::vec2 toUv(glm::vec4 clip) { return glm::vec2(clip) / clip.w * 0.5f + 0.5f; }

// Where the ray through `uv` of `now` (its jittered projection, as the rasteriser sees it) first
// hits the box, in the box's own space (the unit box); nullopt where it sees the sky.
std::optional<glm::vec3> hitBox(const View& now, glm::vec2 uv) {
    glm::mat4 inv = glm::inverse(jittered(now) * viewOf(now.camera) * now.model);
    glm::vec4 a = inv * glm::vec4(uv * 2.0f - 1.0f, 1.0f, 1.0f), b = inv * glm::vec4(uv * 2.0f - 1.0f, 0.5f, 1.0f);
    glm::vec3 origin = glm::vec3(a) / a.w, dir = glm::vec3(b) / b.w - origin;
    float enter = 0.0f, leave = 1e30f;  // slabs of |x|, |y|, |z| <= 0.5
    for (int k = 0; k < 3; ++k) {
        if (std::abs(dir[k]) < 1e-12f) {
            if (std::abs(origin[k]) > 0.5f) return std::nullopt;
            continue;
        }
        float t0 = (-0.5f - origin[k]) / dir[k], t1 = (0.5f - origin[k]) / dir[k];
        enter = std::max(enter, std::min(t0, t1));
        leave = std::min(leave, std::max(t0, t1));
    }
    if (enter > leave) return std::nullopt;
    return origin + enter * dir;
}

// The motion at `uv` (UV units) from the geometry: of the hit point, or of the sky's direction.
glm::vec2 expectedVelocity(const View& now, const View& prev, glm::vec2 uv) {
    glm::mat4 vpNow = projection(now.camera) * viewOf(now.camera), vpPrev = projection(prev.camera) * viewOf(prev.camera);
    if (std::optional<glm::vec3> hit = hitBox(now, uv))
        return toUv(vpNow * now.model * glm::vec4(*hit, 1.0f)) - toUv(vpPrev * prev.model * glm::vec4(*hit, 1.0f));
    glm::vec4 near = glm::inverse(jittered(now)) * glm::vec4(uv * 2.0f - 1.0f, 1.0f, 1.0f);
    glm::vec4 dir(glm::inverse(glm::mat3(viewOf(now.camera))) * (glm::vec3(near) / near.w), 0.0f);
    return toUv(vpNow * dir) - toUv(vpPrev * dir);
}

struct Comparison {
    double maxErrorPx = 0.0, maxMotionPx = 0.0;
    int surface = 0, sky = 0;  // pixels compared
};

// Renders `prev` then `now` and compares the velocity (`resource`) of pixels whose corners all
// see the same thing (box or sky) with the geometry's. `sampleAt`: where in the pixel the
// velocity was taken (SSAA takes the sub-sample nearest the centre).
Comparison compare(Scene& scene, const View& prev, const View& now, const std::string& resource, glm::vec2 sampleAt = {0.5f, 0.5f}) {
    render::Renderer r(test::context(), test::compiler(), scene);
    post::applyEffectList(r.postSettings(), "none");
    render::FrameRequest req;
    req.width = kW;
    req.height = kH;
    req.readResource = resource;
    render::FrameResult f;
    for (const View* v : {&prev, &now}) {
        req.camera = v->camera;
        req.jitter = v->jitter;
        scene.instances[0].transform = v->model;
        f = r.render(req);
    }
    Comparison c;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            auto sees = [&](float dx, float dy) { return hitBox(now, glm::vec2(x + dx, y + dy) / glm::vec2(kW, kH)).has_value(); };
            bool box = sees(0, 0);
            if (sees(1, 0) != box || sees(0, 1) != box || sees(1, 1) != box) continue;  // an edge pixel
            glm::vec2 want = expectedVelocity(now, prev, (glm::vec2(x, y) + sampleAt) / glm::vec2(kW, kH)) * glm::vec2(kW, kH);
            const float* got = &f.resource.f32[(size_t(y) * kW + x) * 4];
            glm::vec2 gotPx = glm::vec2(got[0], got[1]) * glm::vec2(kW, kH);
            c.maxErrorPx = std::max(c.maxErrorPx, double(glm::length(gotPx - want)));
            c.maxMotionPx = std::max(c.maxMotionPx, double(glm::length(want)));
            ++(box ? c.surface : c.sky);
        }
    ::testing::Test::RecordProperty("max_error_px_" + resource, std::to_string(c.maxErrorPx));
    ::testing::Test::RecordProperty("max_motion_px_" + resource, std::to_string(c.maxMotionPx));
    return c;
}

// A camera that moves sideways, up and forward and turns a little, jittered in both frames.
std::pair<View, View> movingCamera(const Scene& scene) {
    View prev = still(scene), now = still(scene);
    now.camera.position += glm::vec3(0.2f, 0.1f, 0.3f);
    now.camera.target += glm::vec3(0.35f, -0.1f, 0.0f);
    prev.jitter = {-0.3f, 0.2f};
    now.jitter = {0.4f, -0.35f};
    return {prev, now};
}

}  // namespace

TEST_F(MotionVectors, CameraMotionMatchesTheGeometryWithTheJitterRemoved) {
    Scene scene = boxScene("none", {2.0f, 1.2f, 0.2f});
    auto [prev, now] = movingCamera(scene);
    Comparison c = compare(scene, prev, now, "lighting.velocity");
    EXPECT_GT(c.surface, 400);
    EXPECT_GT(c.sky, 400);
    EXPECT_GT(c.maxMotionPx, 4.0) << "the test moves the camera by several pixels";
    EXPECT_LT(c.maxErrorPx, 0.1) << "over " << c.surface << " box and " << c.sky << " sky pixels";
}

TEST_F(MotionVectors, ObjectMotionMatchesTheGeometryAndTheSkyStaysStill) {
    Scene scene = boxScene("none", {1.2f, 0.8f, 0.2f});
    View prev = still(scene), now = still(scene);
    now.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, -0.1f, 0.4f)) * glm::rotate(glm::mat4(1.0f), 0.2f, glm::vec3(0, 0, 1)) *
                glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 1, 0)) * prev.model;
    Comparison c = compare(scene, prev, now, "lighting.velocity");
    EXPECT_GT(c.surface, 150);
    EXPECT_GT(c.sky, 400);
    EXPECT_GT(c.maxMotionPx, 4.0);
    EXPECT_LT(c.maxErrorPx, 0.1) << "over " << c.surface << " box and " << c.sky << " sky pixels";
}

TEST_F(MotionVectors, AStillSceneUnderJitterHasNoMotion) {
    Scene scene = boxScene("none", {2.0f, 1.2f, 0.2f});
    View prev = still(scene), now = still(scene);
    prev.jitter = {0.45f, -0.4f};
    now.jitter = {-0.3f, 0.35f};
    Comparison c = compare(scene, prev, now, "lighting.velocity");
    EXPECT_GT(c.surface + c.sky, 1500);
    EXPECT_LT(c.maxErrorPx, 1e-3) << "the jitter moved the image, not the scene";
}

TEST_F(MotionVectors, MsaaAndSsaaKeepTheMotion) {
    for (auto [aa, resource, sampleAt] : {std::tuple{"msaa", "lighting.velocity", 0.5f}, std::tuple{"ssaa", "ssaa.velocity", 0.75f}}) {
        SCOPED_TRACE(aa);
        Scene scene = boxScene(aa, {2.0f, 1.2f, 0.2f});
        auto [prev, now] = movingCamera(scene);
        Comparison c = compare(scene, prev, now, resource, glm::vec2(sampleAt));
        EXPECT_GT(c.surface, 400);
        EXPECT_GT(c.maxMotionPx, 4.0);
        EXPECT_LT(c.maxErrorPx, 0.1) << "over " << c.surface << " box and " << c.sky << " sky pixels";
    }
}
