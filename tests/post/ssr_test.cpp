// Facts about the reflection tracer: the Hi-Z march finds what a pixel-by-pixel march finds in
// fewer steps, glossy reflections blur as their roughness says, a sphere resting on a mirror
// floor reflects as the ray-traced reference does (its contact too), and bad settings are
// one-line errors.
#include "post/ssr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/metrics.h"
#include "analysis/raytrace.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

// A white metal mirror floor with emissive boxes at several distances and heights, under a black
// sky, seen from a low camera: reflections of near and far objects, and rays that pass behind.
Json boxesOnAMirror(double roughness = 0.0) {
    Json models = {{{"shape", "plane"},
                    {"scale", 40.0},
                    {"material", {{"base_color", {1, 1, 1}}, {"metallic", 1.0}, {"roughness", roughness}, {"reflectivity", 1.0}}}}};
    const double boxes[4][4] = {{-1.5, 0.5, 0.0, 0.5}, {0.8, 0.3, 2.0, 0.6}, {2.5, 1.0, 6.0, 1.0}, {-3.0, 0.4, 9.0, 0.8}};
    for (const auto& b : boxes)
        models.push_back({{"shape", "box"},
                          {"position", {b[0], b[1], b[2]}},
                          {"scale", b[3]},
                          {"material", {{"base_color", {0, 0, 0}}, {"emissive", {0.2 + 0.1 * b[2], 1.0, 0.3}}}}});
    return {{"models", models},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"render", {{"ambient", 0.0}, {"aa", "none"}}},
            {"camera", {{"position", {0, 1.2, -5}}, {"target", {0, 0.4, 2}}, {"fov", 50.0}}}};
}

// One frame with only SSR on, `ssr` merged into its settings, reading back `resource`.
Image ssrResource(const Json& doc, const Json& ssr, const std::string& resource, uint32_t w, uint32_t h) {
    Scene scene = parseScene(doc, {});
    render::Renderer r(context(), compiler(), scene);
    post::applyEffectList(r.postSettings(), "ssr");
    Json post = post::writeChainSettings(r.postSettings());
    for (auto& [k, v] : ssr.items()) post["ssr"][k] = v;
    r.postSettings() = post::readChainSettings(post, "test");
    render::FrameRequest req;
    req.width = w;
    req.height = h;
    req.readLdr = false;
    req.readResource = resource;
    return r.render(req).resource;
}

struct HitStats {
    size_t rays = 0, hits = 0;
    double steps = 0;
};

HitStats statsOf(const Image& hits) {
    HitStats s;
    for (size_t i = 0; i < hits.f32.size(); i += 4) {
        if (hits.f32[i + 2] <= 0.0f) continue;  // not traced (sky or not reflective)
        ++s.rays;
        s.steps += hits.f32[i + 2];
        if (hits.f32[i] >= 0.0f) ++s.hits;
    }
    if (s.rays) s.steps /= double(s.rays);
    return s;
}

}  // namespace

class Ssr : public GpuTest {};

TEST_F(Ssr, HiZFindsTheHitsOfAPixelByPixelMarchInFewerSteps) {
    const uint32_t W = 160, H = 96;
    const Json common = {{"glossy", false}, {"statistics", true}, {"max_distance", 40.0}, {"thickness", 0.3}};
    Json brute = common, hiz = common;
    // The DDA at one pixel a step, without jitter or refinement, and steps enough for any ray.
    brute.update({{"variant", "dda"}, {"stride", 1.0}, {"jitter", 0.0}, {"refine", 0}, {"max_steps", 4096}});
    hiz.update({{"variant", "hiz"}, {"levels", 8}, {"max_steps", 4096}});
    Image a = ssrResource(boxesOnAMirror(), brute, "ssr.hits", W, H), b = ssrResource(boxesOnAMirror(), hiz, "ssr.hits", W, H);
    size_t traced = 0, agree = 0, both = 0, close = 0;
    for (size_t i = 0; i < a.f32.size(); i += 4) {
        if (a.f32[i + 2] <= 0.0f) continue;
        ++traced;
        bool ha = a.f32[i] >= 0.0f, hb = b.f32[i] >= 0.0f;
        agree += ha == hb;
        if (!ha || !hb) continue;
        ++both;
        close += std::hypot(a.f32[i] - b.f32[i], a.f32[i + 1] - b.f32[i + 1]) <= 1.5f;
    }
    HitStats sa = statsOf(a), sb = statsOf(b);
    std::printf("rays %zu, both hit %zu, agree %.4f, within 1.5 px %.4f; steps per ray: pixel march %.1f, hiz %.1f\n", traced, both,
                double(agree) / double(traced), double(close) / double(both), sa.steps, sb.steps);
    ASSERT_GT(traced, size_t(W * H / 3)) << "the floor fills the lower part of the frame";
    ASSERT_GT(both, size_t(300)) << "enough reflections of the boxes to compare";
    EXPECT_GT(double(agree) / double(traced), 0.97) << "hit or miss as the pixel march says";
    EXPECT_GT(double(close) / double(both), 0.95) << "at the pixel the pixel march stops at";
    EXPECT_LT(sb.steps, 0.35 * sa.steps) << "steps per ray: hiz " << sb.steps << ", pixel march " << sa.steps;
    // One level is a pixel-by-pixel march itself: the pyramid is what saves the steps.
    hiz["levels"] = 1;
    HitStats flat = statsOf(ssrResource(boxesOnAMirror(), hiz, "ssr.hits", W, H));
    EXPECT_GT(flat.steps, 2.0 * sb.steps) << "one level: " << flat.steps << " steps per ray";
}

namespace {

// A red and a green emissive box side by side, floating 0.9 m above the mirror floor: far enough
// that a rough floor's lobe is several pixels wide where its reflected rays hit them.
Json twoBoxesOnAMirror(double roughness) {
    Json doc = boxesOnAMirror(roughness);
    auto box = [](double x, Json colour) {
        return Json{
            {"shape", "box"}, {"position", {x, 1.2, 2.0}}, {"scale", 0.6}, {"material", {{"base_color", {0, 0, 0}}, {"emissive", colour}}}};
    };
    doc["models"] = {doc["models"][0], box(0.5, {1, 0, 0}), box(1.1, {0, 1, 0})};
    doc["camera"] = {{"position", {0.8, 1.5, -3}}, {"target", {0.8, 0.0, 2}}, {"fov", 50.0}};
    return doc;
}

// Pixels of the red box's reflection (where the trace hit and red leads) into which the green
// box's light has blurred (green above 5% of red).
int redPixelsWithGreen(const Image& refl) {
    int n = 0;
    for (size_t i = 0; i < refl.f32.size(); i += 4) {
        float r = refl.f32[i], g = refl.f32[i + 1], conf = refl.f32[i + 3];
        n += conf > 0.5f && r > 0.01f && r > g && g > 0.05f * r;
    }
    return n;
}

}  // namespace

TEST_F(Ssr, AHitWellWithinReachIsWholeAndOneNearItsEndFades) {
    // The boxes on the mirror lie within a few view units of the floor points that reflect them.
    // Within a reach of 40 a hit away from the screen's edges keeps its whole confidence (a fade
    // over the whole reach took a third off a hit 10 units away); within a reach of 3 the hits in
    // its last fifth fade.
    const uint32_t W = 160, H = 96;
    for (const char* variant : {"linear", "dda", "hiz"}) {
        auto confidences = [&](double reach) {
            Json ssr = {{"variant", variant}, {"glossy", false}, {"statistics", true}, {"max_distance", reach}, {"max_steps", 1024}};
            Image hits = ssrResource(boxesOnAMirror(), ssr, "ssr.hits", W, H);
            std::vector<float> c;
            for (uint32_t y = H / 10; y < H - H / 10; ++y)
                for (uint32_t x = W / 10; x < W - W / 10; ++x) {
                    const float* p = &hits.f32[(size_t(y) * W + x) * 4];
                    if (p[0] >= 0.0f && p[2] > 0.0f) c.push_back(p[3]);
                }
            std::sort(c.begin(), c.end());
            return c;
        };
        std::vector<float> far = confidences(40.0), near = confidences(3.0);
        ASSERT_GT(far.size(), 100u) << variant;
        ASSERT_GT(near.size(), 100u) << variant;
        std::printf("%s: hit confidence, reach 40: median %.3f, 10th percentile %.3f; reach 3: median %.3f, 10th %.3f\n", variant,
                    far[far.size() / 2], far[far.size() / 10], near[near.size() / 2], near[near.size() / 10]);
        // Measured: medians 1.000 (0.960 linear, 0.690 dda, 0.949 hiz with the fade over the whole reach).
        EXPECT_GT(far[far.size() / 2], 0.99f) << variant << ": the median hit within reach";
        // The linear march's hits at a reach of 3 all lie before its last fifth.
        if (std::string(variant) != "linear") {
            EXPECT_LT(near[near.size() / 10], 0.95f) << variant << ": hits at the end of a short reach";
        }
    }
}

TEST_F(Ssr, GlossyReflectionsBlurAsTheirRoughnessSays) {
    // The cone's footprint grows with roughness: a rough floor mixes the two boxes' light across
    // their shared edge in the reflection, a mirror only in the pixel the edge falls in.
    const uint32_t W = 128, H = 96;
    const Json glossy = {{"variant", "hiz"}}, sharp = {{"variant", "hiz"}, {"glossy", false}};
    int mirror = redPixelsWithGreen(ssrResource(twoBoxesOnAMirror(0.0), glossy, "ssr.reflection", W, H));
    int rough = redPixelsWithGreen(ssrResource(twoBoxesOnAMirror(0.5), glossy, "ssr.reflection", W, H));
    int roughSharp = redPixelsWithGreen(ssrResource(twoBoxesOnAMirror(0.5), sharp, "ssr.reflection", W, H));
    EXPECT_GT(rough, 3 * std::max(mirror, 4)) << "roughness 0.5: " << rough << " mixed pixels, mirror: " << mirror;
    EXPECT_LE(roughSharp, mirror + 2) << "without the cone a rough floor's hit stays sharp";
}

TEST_F(Ssr, ASphereOnAMirrorFloorReflectsAsTheRayTracedReferenceDoes) {
    // A rough copper sphere resting on a mirror floor under a sky that brightens upward: the
    // floor's reflection of the sphere, against Embree's, over the floor's pixels. The floor seen
    // from the sphere must show the sky above it, not the camera's view of the floor (which
    // showed the sky's lower half, 6 dB worse on scenes/reflections.json).
    const uint32_t W = 128, H = 80;
    Json doc = {{"models",
                 {{{"shape", "plane"},
                   {"scale", 30.0},
                   {"material", {{"base_color", {0.9, 0.9, 0.9}}, {"metallic", 1.0}, {"roughness", 0.02}, {"reflectivity", 1.0}}}},
                  {{"shape", "sphere"},
                   {"position", {0, 0.6, 0}},
                   {"scale", 1.2},
                   {"material", {{"base_color", {0.95, 0.64, 0.54}}, {"metallic", 1.0}, {"roughness", 0.3}, {"reflectivity", 1.0}}}}}},
                {"environment", {{"path", "/usr/share/blender/datafiles/studiolights/world/sunset.exr"}, {"intensity", 0.6}}},
                {"lights", {{{"type", "directional"}, {"direction", {-0.4, -1.0, 0.5}}, {"intensity", 2.0}, {"shadow", true}}}},
                {"render", {{"aa", "none"}}},
                {"camera", {{"position", {0, 1.0, -4}}, {"target", {0, 0.4, 0}}, {"fov", 45.0}}}};
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(W), int(H));
    Image refl = ssrResource(doc, {{"variant", "hiz"}}, "ssr.reflection", W, H);
    // The floor's pixels under the sphere's mirror image (the lower half of the frame).
    std::vector<float> mask(size_t(W) * H, 0.0f);
    for (uint32_t y = H / 2; y < H; ++y)
        for (uint32_t x = W / 4; x < 3 * W / 4; ++x) mask[size_t(y) * W + x] = rt.reflectivity[size_t(y) * W + x] > 0 ? 1.0f : 0.0f;
    double psnr = analysis::psnrMasked(analysis::displayEncode(refl), analysis::displayEncode(rt.reflection), mask);
    // 21.9 dB measured on lavapipe; 16.6 dB with the camera's view of the floor.
    EXPECT_GT(psnr, 20.0) << "the sphere's reflection against the ray-traced one";
}

TEST_F(Ssr, ABallOnAMirrorNeitherSmearsNorPartsFromItsReflection) {
    // An emissive ball resting on a perfect mirror under a black sky: the floor shows the ball's
    // mirror image, touching it at the contact point. Rays from the floor beside the contact pass
    // just behind the ball's flank: with one thickness for every object they hit it there and
    // the image grows shoulders; bounded by the ball's back faces they go on, as the ray-traced
    // reference's do. Counted: floor pixels where the two disagree on showing the ball, off the
    // reference image's outline (where a pixel's centre decides).
    const uint32_t W = 256, H = 160;
    Json doc = {{"models",
                 {{{"shape", "plane"},
                   {"scale", 30.0},
                   {"material", {{"base_color", {1, 1, 1}}, {"metallic", 1.0}, {"roughness", 0.0}, {"reflectivity", 1.0}}}},
                  {{"shape", "sphere"},
                   {"position", {0, 0.6, 0}},
                   {"scale", 1.2},
                   {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1.0, 0.5, 0.2}}}}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", 0.0}, {"aa", "none"}}},
                {"camera", {{"position", {0, 1.0, -4}}, {"target", {0, 0.4, 0}}, {"fov", 45.0}}}};
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(W), int(H));
    auto ball = [&](const Image& img, uint32_t x, uint32_t y) { return img.f32[(size_t(y) * W + x) * 4] > 0.5f; };
    auto onOutline = [&](uint32_t x, uint32_t y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (ball(rt.reflection, x + dx, y + dy) != ball(rt.reflection, x, y)) return true;
        return false;
    };
    auto wrongPixels = [&](bool backFaces) {
        Image refl = ssrResource(doc, {{"variant", "hiz"}, {"back_faces", backFaces}}, "ssr.reflection", W, H);
        int wrong = 0;
        for (uint32_t y = 1; y + 1 < H; ++y)
            for (uint32_t x = 1; x + 1 < W; ++x)
                if (rt.reflectivity[size_t(y) * W + x] > 0 && ball(rt.reflection, x, y) != ball(refl, x, y) && !onOutline(x, y)) ++wrong;
        return wrong;
    };
    int bounded = wrongPixels(true), thick = wrongPixels(false);
    std::printf("floor pixels wrong about the ball: %d with its back faces, %d with one thickness\n", bounded, thick);
    // Measured on lavapipe: 2 with back faces, 20 without (the shoulders beside the contact);
    // the bounds leave another rasteriser a few pixels either way.
    EXPECT_LE(bounded, 7) << "with the ball's back faces";
    EXPECT_GE(thick, 12) << "without them, the error this test looks for should show (else the scene tests nothing)";
}

TEST_F(Ssr, StochasticGlossySpreadsABrightPanelAsTheRayTracedReferenceDoes) {
    // A narrow bright panel standing behind a rough floor under a black sky: the reference's
    // floor shows the panel's glossy streak far below its mirror image, where the cone's mirror
    // ray sees only the sky. Rays drawn from the lobe find the panel there too.
    const uint32_t W = 128, H = 80;
    Json doc = {{"models",
                 {{{"shape", "plane"},
                   {"scale", 30.0},
                   {"material", {{"base_color", {0.9, 0.9, 0.9}}, {"metallic", 1.0}, {"roughness", 0.35}, {"reflectivity", 1.0}}}},
                  {{"shape", "box"},
                   {"position", {0, 1.2, 3}},
                   {"scale", {0.3, 1.6, 0.05}},
                   {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1.0, 0.6, 0.3}}, {"emissive_strength", 4.0}}}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", 0.0}, {"aa", "none"}}},
                {"camera", {{"position", {0, 1.0, -3}}, {"target", {0, 0.5, 2}}, {"fov", 50.0}}}};
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(W), int(H));
    Image truth = analysis::displayEncode(rt.reflection);
    auto psnrOf = [&](const char* method) {
        Image refl = ssrResource(doc, {{"variant", "hiz"}, {"glossy_method", method}}, "ssr.reflection", W, H);
        return analysis::psnrMasked(analysis::displayEncode(refl), truth, rt.reflectivity);
    };
    double cone = psnrOf("cone"), stochastic = psnrOf("stochastic");
    std::printf("floor against the ray-traced reflection: cone %.1f dB, stochastic %.1f dB\n", cone, stochastic);
    // Measured on lavapipe: cone 17.7 dB, stochastic 20.0 dB (16 rays a resolve).
    EXPECT_GT(stochastic, cone + 1.0) << "cone " << cone << " dB, stochastic " << stochastic << " dB";
}

TEST(SsrSettings, BadSettingsAreOneLineErrors) {
    auto error = [](const char* json) { return errorOf([&] { post::readChainSettings(Json::parse(json), "scene.json"); }); };
    EXPECT_EQ(error(R"({"ssr": {"variant": "cone"}})"), "scene.json: post.ssr.variant: 'cone' is not one of: linear, dda, hiz");
    EXPECT_EQ(error(R"({"ssr": {"variant": "hiz", "levels": 0}})"), "scene.json: post.ssr.levels: 0 is out of range [1, 12]");
    EXPECT_EQ(error(R"({"ssr": {"variant": "hiz", "levels": 13}})"), "scene.json: post.ssr.levels: 13 is out of range [1, 12]");
    EXPECT_EQ(error(R"({"ssr": {"max_steps": 0}})"), "scene.json: post.ssr.max_steps: 0 is out of range [1, 4096]");
    EXPECT_EQ(error(R"({"ssr": {"glossy_method": "noisy"}})"),
              "scene.json: post.ssr.glossy_method: 'noisy' is not one of: auto, cone, stochastic");
    EXPECT_EQ(error(R"({"ssr": {"glossy_method": "stochastic", "resolve_radius": 9}})"),
              "scene.json: post.ssr.resolve_radius: 9 is out of range [0, 8]");
    EXPECT_EQ(error(R"({"ssr": {"glossy_method": "stochastic", "resolve_rays": 0}})"),
              "scene.json: post.ssr.resolve_rays: 0 is out of range [1, 64]");
    post::ChainSettings s = post::readChainSettings(Json::parse(R"({"ssr": {"variant": "hiz", "levels": 5, "glossy": false}})"), "x");
    EXPECT_EQ(s.get<post::SsrSettings>().hiz.levels, 5);
    EXPECT_FALSE(s.get<post::SsrSettings>().glossy);
}
