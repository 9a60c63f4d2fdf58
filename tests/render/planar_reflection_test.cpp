// Facts about the planar reflection (render/planar_reflection.h): a mirror floor shows, where the
// ray-traced reference does, what lies above the camera's frame (which SSR cannot see); what lies
// behind the plane stays out of it; a rough floor blurs it, and reflects the sky, as the
// reference does; and a zero normal is a one-line error.
#include "render/planar_reflection.h"

#include <cmath>
#include <cstdio>

#include "analysis/metrics.h"
#include "analysis/raytrace.h"
#include "post/chain.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

constexpr uint32_t kPlanarW = 192, kPlanarH = 108;

// A white metal slab (the demo's kind of floor: a box whose top is the plane y = 0) under a black
// sky, seen from above, and a green emissive box high over the floor, above the camera's frame:
// only its mirror image is in view. `below`: a red emissive box under the floor as well, which
// the camera cannot see and a mirror on the floor must not show.
Json floorUnderAHighBox(double roughness, bool below = false) {
    Json models = {{{"shape", "box"},
                    {"position", {0.0, -0.1, 0.0}},
                    {"scale", {30.0, 0.2, 30.0}},
                    {"material", {{"base_color", {1, 1, 1}}, {"metallic", 1.0}, {"roughness", roughness}, {"reflectivity", 1.0}}}},
                   {{"shape", "box"},
                    {"position", {0.0, 5.0, 6.0}},
                    {"scale", 1.0},
                    {"material", {{"base_color", {0, 0, 0}}, {"emissive", {0.0, 1.0, 0.0}}, {"emissive_strength", 4.0}}}}};
    if (below)
        models.push_back({{"shape", "box"},
                          {"position", {0.0, -2.0, 3.0}},
                          {"scale", 1.0},
                          {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1.0, 0.0, 0.0}}, {"emissive_strength", 4.0}}}});
    return {{"models", models},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"render", {{"ambient", 0.0}, {"aa", "none"}}},
            {"camera", {{"position", {0, 1.5, -5}}, {"target", {0, 0, 2}}, {"fov", 45.0}}}};
}

// SSR's reflection (ssr.reflection) of one frame with only SSR on, the planar reflection on or off.
Image reflectionOf(Json doc, bool planar) {
    doc["render"]["planar_reflection"] = planar;
    Scene scene = parseScene(doc, {});
    render::Renderer r(context(), compiler(), scene);
    post::applyEffectList(r.postSettings(), "ssr");
    render::FrameRequest req;
    req.width = kPlanarW;
    req.height = kPlanarH;
    req.readLdr = false;
    req.readResource = "ssr.reflection";
    return r.render(req).resource;
}

// The sum of channel c over the image and the centroid of its pixels weighted by it.
struct Glow {
    double total = 0, x = 0, y = 0;
};
Glow lightIn(const Image& img, int c) {
    Glow l;
    for (uint32_t y = 0; y < kPlanarH; ++y)
        for (uint32_t x = 0; x < kPlanarW; ++x) {
            double v = img.f32[(size_t(y) * kPlanarW + x) * 4 + size_t(c)];
            l.total += v, l.x += v * (x + 0.5), l.y += v * (y + 0.5);
        }
    if (l.total > 0) l.x /= l.total, l.y /= l.total;
    return l;
}

}  // namespace

class PlanarReflection : public GpuTest {};

TEST_F(PlanarReflection, AMirrorFloorShowsWhatIsAboveTheFrameWhereTheReferenceDoes) {
    Json doc = floorUnderAHighBox(0.0);
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(kPlanarW), int(kPlanarH));
    const Glow truth = lightIn(rt.reflection, 1), planar = lightIn(reflectionOf(doc, true), 1), ssr = lightIn(reflectionOf(doc, false), 1);
    ASSERT_GT(truth.total, 100.0) << "the box's mirror image is in view";
    // The whole image of the box, where the reference has it: the mirrored view is the same
    // projection, so its pixel is the floor pixel's own.
    EXPECT_NEAR(planar.total / truth.total, 1.0, 0.1);
    EXPECT_NEAR(planar.x, truth.x, 0.5);
    EXPECT_NEAR(planar.y, truth.y, 0.5);
    // Screen space has nothing of it: the box is off screen.
    EXPECT_LT(ssr.total, 0.05 * truth.total) << "SSR alone sees the box: the scene does not test the planar reflection";
}

TEST_F(PlanarReflection, WhatLiesBehindThePlaneStaysOutOfIt) {
    // The red box under the floor is in the mirrored view's frustum, above the floor once
    // mirrored: only the clip at the plane keeps it out (and keeps the slab's own underside from
    // covering the whole reflection).
    Image refl = reflectionOf(floorUnderAHighBox(0.0, true), true);
    const Glow red = lightIn(refl, 0), green = lightIn(refl, 1);
    ASSERT_GT(green.total, 100.0);
    EXPECT_LT(red.total, 0.02 * green.total) << "the box under the floor shows in its reflection";
}

TEST_F(PlanarReflection, ARoughFloorBlursItAsTheReferenceDoes) {
    // Roughness 0.3: the box's reflection spreads over the GGX lobe, its tail far beyond the
    // lobe's half-width. The spread of the light (its second moment about its centre) and its
    // total are the reference's: 18.6 px against 18.2 and 590 against 548 on lavapipe. (A ray
    // that hit, read thinned by the sky beside the box, lost half the light: 0.48 of it, 11 px.)
    Json doc = floorUnderAHighBox(0.3);
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(kPlanarW), int(kPlanarH));
    Image planar = reflectionOf(doc, true);
    auto spread = [](const Image& img) {
        Glow l = lightIn(img, 1);
        double m2 = 0;
        for (uint32_t y = 0; y < kPlanarH; ++y)
            for (uint32_t x = 0; x < kPlanarW; ++x) {
                double v = img.f32[(size_t(y) * kPlanarW + x) * 4 + 1], dx = x + 0.5 - l.x, dy = y + 0.5 - l.y;
                m2 += v * (dx * dx + dy * dy);
            }
        return std::sqrt(m2 / std::max(l.total, 1e-9));
    };
    const double sharp = spread(reflectionOf(floorUnderAHighBox(0.0), true)), truth = spread(rt.reflection), ours = spread(planar);
    const double light = lightIn(planar, 1).total, lightTruth = lightIn(rt.reflection, 1).total;
    std::printf("rough floor: spread %.1f px (reference %.1f, sharp %.1f), light %.0f (reference %.0f)\n", ours, truth, sharp, light,
                lightTruth);
    EXPECT_GT(truth, 1.5 * sharp) << "the reference blurs: the roughness is not visible in this view";
    EXPECT_NEAR(ours / truth, 1.0, 1.0 / 3.0) << "spread " << ours << " px against the reference's " << truth << " (sharp " << sharp << ")";
    EXPECT_NEAR(light / lightTruth, 1.0, 0.15);
}

TEST_F(PlanarReflection, ARoughFloorReflectsTheSkyAsTheReferenceDoes) {
    // The demo's floor (roughness 0.15) alone under the sunset map, seen at a grazing angle: every
    // ray of the resolve meets the sky. Its FLIP against Embree's over the floor, beside the
    // reference's own (a second draw of its rays): each ray reading the map along itself, as the
    // reference's do, measured 0.057 against the reference's 0.023 on lavapipe; reading it
    // blurred over the ray's share of the lobe (the prefiltered mips) 0.122.
    Json doc = {{"models",
                 {{{"shape", "box"},
                   {"position", {0.0, -0.1, 0.0}},
                   {"scale", {40.0, 0.2, 40.0}},
                   {"material", {{"base_color", {0.05, 0.05, 0.06}}, {"roughness", 0.15}, {"metallic", 0.0}, {"reflectivity", 0.8}}}}}},
                {"environment", {{"path", "/usr/share/blender/datafiles/studiolights/world/sunset.exr"}}},
                {"render", {{"aa", "none"}}},
                {"camera", {{"position", {0, 1.2, -5}}, {"target", {0, 0.6, 2}}, {"fov", 50.0}}}};
    Scene scene = parseScene(doc, {});
    analysis::ReflectionReference rt = analysis::traceReflections(scene, scene.camera, int(kPlanarW), int(kPlanarH), true);
    const Image truth = analysis::displayEncode(rt.reflection);
    auto flipOnFloor = [&](const Image& img) {
        return analysis::maskedMean(analysis::flip(truth, analysis::displayEncode(img)).map, rt.reflectivity);
    };
    const double ours = flipOnFloor(reflectionOf(doc, true)), again = flipOnFloor(rt.secondDraw);
    std::printf("rough floor under the sky: FLIP %.3f (the reference again: %.3f)\n", ours, again);
    EXPECT_LT(ours, again + 0.06) << "the floor's sky against the ray-traced one";
}

TEST(PlanarReflectionSettings, AZeroNormalIsAOneLineError) {
    RenderSettings rs;
    rs.planarReflection = true;
    rs.planarNormal = glm::vec3(0.0f);
    try {
        render::reflectionPlane(rs);
        FAIL() << "no error";
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("render.planar_normal"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    rs.planarNormal = {0.0f, 2.0f, 0.0f};
    rs.planarOffset = 1.0f;
    EXPECT_EQ(render::reflectionPlane(rs), glm::vec4(0.0f, 1.0f, 0.0f, -0.5f)) << "the plane n·p = offset with n unit length";
    // The reflection maps a point above the plane to its mirror image below it.
    glm::vec4 p = render::planeReflection({0.0f, 1.0f, 0.0f}, 0.5f) * glm::vec4(1.0f, 2.0f, 3.0f, 1.0f);
    EXPECT_NEAR(p.y, -1.0f, 1e-6f);
    EXPECT_NEAR(p.x, 1.0f, 1e-6f);
    EXPECT_NEAR(p.z, 3.0f, 1e-6f);
}
