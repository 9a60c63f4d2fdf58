// Ambient occlusion (post/ao.h): facts about its pixels. On a floor beside a wall GTAO matches the
// closed-form cosine-weighted visibility, and the ray-traced reference matches it more tightly;
// an open plane is unoccluded at any view; AO darkens ambient light in a crease and never the
// direct light; half-resolution AO keeps a silhouette's edge; accumulation over TAA's frames
// converges; bad settings are one-line errors.
#include "post/ao.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/raytrace.h"
#include "core/math.h"
#include "render/renderer.h"
#include "support/ao_analytic.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

class Ao : public test::GpuTest {};

// A floor (y = 0, 40 wide) meeting a wall (z = kWallZ, facing the camera, 20 wide): for the
// radius used and points near x = 0 both act as infinite.
constexpr float kWallZ = 2.0f, kRadius = 2.0f;

Json floorDoc(bool wall, glm::vec3 eye, glm::vec3 target) {
    Json models = {{{"shape", "plane"}, {"scale", 40.0}}};
    if (wall) models.push_back({{"shape", "plane"}, {"position", {0, 0, kWallZ}}, {"rotation", {-90, 0, 0}}, {"scale", 20.0}});
    return {{"models", models},
            {"camera", {{"position", {eye.x, eye.y, eye.z}}, {"target", {target.x, target.y, target.z}}, {"fov", 40.0}}}};
}

// AO's settings for the exact comparison: a hard cutoff at the radius, many slices and steps,
// no blur (it would mix distances), nothing accumulated.
void exactGtao(post::AoSettings& s) {
    s.enabled = true;
    s.variant = post::AoVariant::gtao;
    s.radius = kRadius;
    s.gtao.falloff = 0.0f;
    s.gtao.slices = 16;
    s.gtao.steps = 32;
    s.denoisePasses = 0;
}

// The frame's ao.visibility (R, G) with the chain's AO set by `tweak` and nothing else on.
Image visibility(const Scene& scene, uint32_t w, uint32_t h, const std::function<void(post::AoSettings&)>& tweak, int frames = 1,
                 const std::string& effects = "ao") {
    render::Renderer r(test::context(), test::compiler(), scene);
    post::applyEffectList(r.postSettings(), effects);
    tweak(r.postSettings().get<post::AoSettings>());
    render::FrameRequest req;
    req.width = w;
    req.height = h;
    req.readResource = "ao.visibility";
    render::FrameResult f;
    for (int i = 0; i < frames; ++i) f = r.render(req);
    return f.resource;
}

float rAt(const Image& img, int x, int y) { return img.f32[(size_t(y) * img.width + x) * 4]; }

// Where the ray through pixel (x, y)'s centre meets the plane `axis` = `value`.
glm::vec3 pixelOnPlane(const Camera& cam, int w, int h, int x, int y, int axis, float value) {
    glm::mat4 vp = perspectiveReversedZ(glm::radians(cam.fov), float(w) / h, cam.zNear, cam.zFar) * viewMatrix(cam.position, cam.target);
    glm::vec4 p = glm::inverse(vp) * glm::vec4((x + 0.5f) / w * 2 - 1, (y + 0.5f) / h * 2 - 1, 0.5f, 1.0f);
    glm::vec3 d = glm::normalize(glm::vec3(p) / p.w - cam.position);
    return cam.position + d * ((value - cam.position[axis]) / d[axis]);
}

}  // namespace

TEST_F(Ao, GtaoOnAFloorBesideAWallMatchesTheClosedForm) {
    const int W = 128, H = 96;
    Scene s = parseScene(floorDoc(true, {0, 4.5f, -2.5f}, {0, 0.8f, 1.0f}), "");
    Image gpu = visibility(s, W, H, exactGtao);
    analysis::AmbientOcclusionReference rt = analysis::traceAmbientOcclusion(s, s.camera, W, H, kRadius, 1024);
    glm::mat4 vp = perspectiveReversedZ(glm::radians(s.camera.fov), float(W) / H, s.camera.zNear, s.camera.zFar) *
                   viewMatrix(s.camera.position, s.camera.target);
    double worstGpu = 0, worstRt = 0;
    for (float a : {0.05f, 0.1f, 0.25f, 0.5f, 0.8f, 1.2f}) {
        glm::vec3 px = projectToPixel(vp, {0, 0, kWallZ - a * kRadius}, W, H);
        int y = int(px.y);
        double gpuMean = 0, rtMean = 0, expected = 0;
        for (int x = int(px.x) - 2; x <= int(px.x) + 2; ++x) {
            double d = kWallZ - pixelOnPlane(s.camera, W, H, x, y, 1, 0.0f).z;
            ASSERT_GT(d, 0.0);
            expected += test::wallVisibility(d, kRadius) / 5;
            gpuMean += rAt(gpu, x, y) / 5;
            rtMean += rt.visibility[size_t(y) * W + x] / 5;
        }
        worstGpu = std::max(worstGpu, std::abs(gpuMean - expected));
        worstRt = std::max(worstRt, std::abs(rtMean - expected));
    }
    // Measured (lavapipe, 128×96): GTAO at most 0.0097 off (at d = R/2), the ray-traced
    // reference (1024 rays) 0.0013.
    EXPECT_LT(worstGpu, 0.02);
    EXPECT_LT(worstRt, 0.004);
    EXPECT_LT(worstRt, worstGpu);
}

TEST_F(Ao, AnOpenPlaneIsUnoccludedAtAnyView) {
    // From above, obliquely, and from 20 cm over it toward the horizon; both variants, at full
    // and half resolution, with their default settings. Measured (lavapipe, 64×48): SSAO 1
    // everywhere, GTAO at least 0.9985 (mean 0.9992). Without the searches' interpolated depth
    // (post/ao_common.hlsli, depthBetween) it was 0.954 at the grazing view's horizon.
    const std::pair<glm::vec3, glm::vec3> views[] = {{{0, 6, -1}, {0, 0, 0}}, {{0, 2, -4}, {0, 0, 0}}, {{0, 0.2f, -2}, {0, 0, 6}}};
    for (auto [eye, target] : views)
        for (post::AoVariant v : {post::AoVariant::ssao, post::AoVariant::gtao})
            for (bool half : {false, true}) {
                Scene s = parseScene(floorDoc(false, eye, target), "");
                Image vis = visibility(s, 64, 48, [&](post::AoSettings& a) {
                    a.enabled = true;
                    a.variant = v;
                    a.halfResolution = half;
                });
                float least = 1.0f;
                double mean = 0;
                for (int y = 0; y < 48; ++y)
                    for (int x = 0; x < 64; ++x) least = std::min(least, rAt(vis, x, y)), mean += rAt(vis, x, y) / (64.0 * 48.0);
                EXPECT_GT(mean, 0.999) << nameOf(v) << (half ? " half" : "") << " from " << eye.y;
                EXPECT_GT(least, 0.995f) << nameOf(v) << (half ? " half" : "") << " from " << eye.y;
            }
}

namespace {

// A box resting on a floor and a sphere touching it, under one directional light (shadowed),
// with `ambient` constant ambient light; black sky, no image-based light.
Json restingDoc(double ambient, bool sun) {
    Json doc = {{"models",
                 {{{"shape", "plane"}, {"scale", 20.0}},
                  {{"shape", "box"}, {"position", {-0.6, 0.4, 0}}, {"scale", 0.8}},
                  {{"shape", "sphere"}, {"position", {0.7, 0.35, -0.2}}, {"scale", 0.7}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", ambient}}},
                {"camera", {{"position", {0, 2.2, -3}}, {"target", {0, 0.2, 0}}, {"fov", 45.0}}}};
    if (sun) doc["lights"] = {{{"type", "directional"}, {"direction", {0.3, -1, 0.4}}, {"intensity", 2.0}}};
    return doc;
}

Image hdrWith(const Scene& scene, const std::string& effects) {
    render::Renderer r(test::context(), test::compiler(), scene);
    post::applyEffectList(r.postSettings(), effects);
    render::FrameRequest req;
    req.width = 64;
    req.height = 48;
    req.readHdr = true;
    return r.render(req).hdr;
}

}  // namespace

TEST_F(Ao, NeverDarkensDirectLight) {
    Scene s = parseScene(restingDoc(0.0, true), "");
    Image off = hdrWith(s, "none"), on = hdrWith(s, "ao");
    double worst = 0, lit = 0;
    for (size_t i = 0; i < off.f32.size(); ++i) worst = std::max(worst, double(std::abs(off.f32[i] - on.f32[i]))), lit += off.f32[i];
    EXPECT_GT(lit, 10.0);  // the light reaches the scene
    EXPECT_EQ(worst, 0.0);
}

TEST_F(Ao, DarkensAmbientLightInCreasesOnly) {
    Scene s = parseScene(restingDoc(1.0, false), "");
    Image off = hdrWith(s, "none");
    glm::mat4 vp = perspectiveReversedZ(glm::radians(45.0f), 64.0f / 48.0f, s.camera.zNear, s.camera.zFar) *
                   viewMatrix(s.camera.position, s.camera.target);
    auto ratio = [&](const Image& on, glm::vec3 world) {
        glm::vec3 px = projectToPixel(vp, world, 64, 48);
        return test::hdrAt(on, int(px.x), int(px.y)).g / test::hdrAt(off, int(px.x), int(px.y)).g;
    };
    for (const char* variant : {"ssao", "gtao"}) {
        render::Renderer r(test::context(), test::compiler(), s);
        post::applyEffectList(r.postSettings(), "ao");
        ASSERT_TRUE(parseChoice(variant, r.postSettings().get<post::AoSettings>().variant));
        render::FrameRequest req;
        req.width = 64;
        req.height = 48;
        req.readHdr = true;
        Image on = r.render(req).hdr;
        // Measured: 0.774 (GTAO) and 0.878 (SSAO) 5 cm before the box, 0.478 and 0.641 before the
        // sphere's contact; 1.000 on the open floor and the box's top.
        const bool gtao = std::string(variant) == "gtao";
        EXPECT_LT(ratio(on, {-0.6f, 0.0f, -0.45f}), gtao ? 0.85f : 0.92f) << variant << ": the floor where the box's front meets it";
        EXPECT_LT(ratio(on, {0.7f, 0.0f, -0.42f}), gtao ? 0.6f : 0.75f) << variant << ": the floor just before the sphere's contact";
        EXPECT_GT(ratio(on, {1.2f, 0.0f, -1.0f}), 0.98f) << variant << ": open floor";
        EXPECT_GT(ratio(on, {-0.6f, 0.8f, 0.0f}), 0.98f) << variant << ": the box's top";
    }
}

TEST_F(Ao, HalfResolutionKeepsASilhouettesEdge) {
    // A box floating in front of the crease of a floor and a wall: along a row just above the
    // crease the wall's occlusion (about 0.7, varying slowly) meets the box's open front face at
    // its silhouette. Half-resolution AO upsampled by depth must agree with full resolution
    // except within 2 px of that edge.
    const uint32_t W = 96, H = 72;
    Json doc = floorDoc(true, {0, 1.2f, -3.0f}, {0, 0.4f, kWallZ});
    doc["models"].push_back({{"shape", "box"}, {"position", {0, 0.5, -0.5}}, {"scale", {0.8, 0.8, 0.2}}});
    Scene s = parseScene(doc, "");
    auto tuned = [](bool half) {
        return [half](post::AoSettings& a) {
            a.enabled = true;
            a.halfResolution = half;
            a.gtao.slices = 8;  // little noise: what differs is the resolution
            a.gtao.steps = 8;
        };
    };
    Image full = visibility(s, W, H, tuned(false)), half = visibility(s, W, H, tuned(true));
    glm::mat4 vp = perspectiveReversedZ(glm::radians(40.0f), float(W) / H, s.camera.zNear, s.camera.zFar) *
                   viewMatrix(s.camera.position, s.camera.target);
    // The box's front face spans these pixels; the crease runs behind it at z = kWallZ.
    glm::vec3 left = projectToPixel(vp, {0.4f, 0.5f, -0.6f}, W, H), right = projectToPixel(vp, {-0.4f, 0.5f, -0.6f}, W, H);
    const int y = int(projectToPixel(vp, {0, 0.1f, kWallZ}, W, H).y);
    ASSERT_GT(y, int(projectToPixel(vp, {0, 0.9f, -0.6f}, W, H).y)) << "the row must cross the box";
    ASSERT_LT(y, int(projectToPixel(vp, {0, 0.1f, -0.6f}, W, H).y));
    int far = 0, checked = 0;
    double darkest = 1.0;
    // Not within 8 px of the image's sides: there the searches leave the screen at different
    // distances at the two resolutions (measured: up to 0.13 apart 4 px from the side).
    for (int x = 8; x < int(W) - 8; ++x) {
        float e = std::min(std::abs(float(x) + 0.5f - left.x), std::abs(float(x) + 0.5f - right.x));
        darkest = std::min(darkest, double(rAt(full, x, y)));
        if (e <= 2.0f) continue;
        ++checked;
        if (std::abs(rAt(half, x, y) - rAt(full, x, y)) > 0.1f) ++far;
    }
    EXPECT_LT(darkest, 0.8) << "the wall must be dark for the edge to show";
    EXPECT_GT(checked, int(W) / 2);
    EXPECT_EQ(far, 0) << "pixels more than 2 px from the silhouette where half resolution differs by > 0.1";
}

TEST_F(Ao, AccumulatesOverTaasFrames) {
    // One slice and no blur is noisy; with TAA on, the noise moves each frame and the history
    // averages it: after 16 frames the floor's visibility is far nearer the 16-slice result than
    // one frame's (measured on lavapipe: mean error 0.047 after one frame, 0.012 after 16).
    Scene s = parseScene(restingDoc(1.0, false), "");
    auto noisy = [](post::AoSettings& a) {
        a.enabled = true;
        a.gtao.slices = 1;
        a.denoisePasses = 0;
    };
    Image exact = visibility(s, 64, 48, [](post::AoSettings& a) {
        a.enabled = true;
        a.gtao.slices = 16;
        a.denoisePasses = 0;
    });
    auto error = [&](const Image& v) {
        double e = 0;
        for (int y = 24; y < 48; ++y)
            for (int x = 0; x < 64; ++x) e += std::abs(rAt(v, x, y) - rAt(exact, x, y)) / (24.0 * 64.0);
        return e;
    };
    double one = error(visibility(s, 64, 48, noisy, 1, "ao,taa")), many = error(visibility(s, 64, 48, noisy, 16, "ao,taa"));
    EXPECT_LT(many, 0.5 * one);
    // Without accumulation the frames are alike: no gain.
    double still = error(visibility(
        s, 64, 48, [&](post::AoSettings& a) { noisy(a), a.temporal = false; }, 16, "ao,taa"));
    EXPECT_GT(still, 0.8 * one);
}

TEST_F(Ao, RendersWithEveryAntiAliasingAndVariant) {
    // MSAA (AO reads the G-buffer's first sample) and SSAA (AO at the supersampled size), each
    // variant at full and half resolution: an open patch of floor stays unoccluded, the crease
    // before the box is darker, and the validation layer stays quiet.
    for (const char* aa : {"msaa", "ssaa"})
        for (const char* variant : {"ssao", "gtao"})
            for (bool half : {false, true}) {
                Json doc = restingDoc(1.0, false);
                doc["render"]["aa"] = aa;
                Scene s = parseScene(doc, "");
                render::Renderer r(test::context(), test::compiler(), s);
                post::applyEffectList(r.postSettings(), "ao");
                auto& a = r.postSettings().get<post::AoSettings>();
                ASSERT_TRUE(parseChoice(variant, a.variant));
                a.halfResolution = half;
                render::FrameRequest req;
                req.width = 48;
                req.height = 36;
                req.readHdr = true;
                Image on = r.render(req).hdr;
                glm::mat4 vp = perspectiveReversedZ(glm::radians(45.0f), 48.0f / 36.0f, s.camera.zNear, s.camera.zFar) *
                               viewMatrix(s.camera.position, s.camera.target);
                auto at = [&](glm::vec3 w) {
                    glm::vec3 px = projectToPixel(vp, w, 48, 36);
                    return test::hdrAt(on, int(px.x), int(px.y)).g;
                };
                EXPECT_LT(at({0.7f, 0.0f, -0.42f}), 0.9f * at({1.2f, 0.0f, -1.0f})) << aa << " " << variant << (half ? " half" : "");
            }
}

TEST(AoSettings, BadValuesAreOneLineErrorsNamingTheField) {
    const std::pair<Json, const char*> bad[] = {{{{"radius", 0.0}}, "post.ao.radius"},
                                                {{{"radius", -1.0}}, "post.ao.radius"},
                                                {{{"variant", "ssao"}, {"samples", 0}}, "post.ao.samples"},
                                                {{{"slices", 17}}, "post.ao.slices"},
                                                {{{"steps", 0}}, "post.ao.steps"},
                                                {{{"variant", "hbao"}}, "post.ao.variant"},
                                                {{{"denoise_passes", 9}}, "post.ao.denoise_passes"}};
    for (const auto& [fields, name] : bad) {
        std::string e = test::errorOf([&] { post::readChainSettings(Json{{"ao", fields}}, "scene.json"); });
        EXPECT_NE(e.find(name), std::string::npos) << fields.dump() << ": " << e;
        EXPECT_NE(e.find("scene.json"), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}
