// Facts about the scene passes: geometric anti-aliasing against a 16× supersampled reference,
// normal maps, and the directional light's shadow.
#include "core/math.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

// A white emissive quad, rotated about the view axis so its edges are slanted, on black.
Json edgeScene(const std::string& aa, int samples, int factor) {
    return {{"models",
             {{{"shape", "box"},
               {"rotation", {0, 0, 17}},
               {"scale", {1.4, 1.0, 0.1}},
               {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1, 1, 1}}}}}}},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
            {"render", {{"aa", aa}, {"msaa_samples", samples}, {"ssaa_factor", factor}, {"ambient", 0.0}}}};
}

double meanAbsDiff(const Image& a, const Image& b) {
    double s = 0;
    for (size_t i = 0; i < a.f32.size(); i += 4) s += std::abs(a.f32[i] - b.f32[i]);
    return s / double(a.f32.size() / 4);
}

}  // namespace

class ScenePasses : public GpuTest {};

TEST_F(ScenePasses, AntiAliasingApproachesSupersampledReference) {
    const uint32_t W = 64, H = 48;
    Image ref = renderDoc(edgeScene("ssaa", 1, 4), W, H).frame.hdr;  // 16 samples per pixel
    double none = meanAbsDiff(renderDoc(edgeScene("none", 1, 1), W, H).frame.hdr, ref);
    double msaa4 = meanAbsDiff(renderDoc(edgeScene("msaa", 4, 1), W, H).frame.hdr, ref);
    double ssaa2 = meanAbsDiff(renderDoc(edgeScene("ssaa", 1, 2), W, H).frame.hdr, ref);
    RecordProperty("none", std::to_string(none));
    EXPECT_GT(none, 0.005) << "the edge must be aliased without AA for this test to mean anything";
    // lavapipe offers 1× and 4× only; where 2× exists it must sit between them.
    const auto& limits = context().properties().limits;
    if (limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts & VK_SAMPLE_COUNT_2_BIT) {
        double msaa2 = meanAbsDiff(renderDoc(edgeScene("msaa", 2, 1), W, H).frame.hdr, ref);
        EXPECT_LT(msaa2, none);
        EXPECT_LT(msaa4, msaa2);
    }
    EXPECT_LT(msaa4, none);
    EXPECT_LT(ssaa2, none);
    EXPECT_LT(msaa4, 0.5 * none);
}

TEST_F(ScenePasses, NormalMapChangesShadingWhereTheMapSays) {
    TempDir dir;
    // Left half flat (0,0,1); right half tilted toward tangent +X: n = (0.6, 0, 0.8).
    Image map;
    map.width = 16;
    map.height = 16;
    map.u8.resize(16 * 16 * 4);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            uint8_t* p = &map.u8[(y * 16 + x) * 4];
            glm::vec3 n = x < 8 ? glm::vec3(0, 0, 1) : glm::vec3(0.6f, 0, 0.8f);
            for (int c = 0; c < 3; ++c) p[c] = uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255));
            p[3] = 255;
        }
    writePng(dir.path / "normal.png", map);
    // A plane facing the camera (rotated to face -Z), lit by a directional light from the camera.
    auto doc = [&](bool withMap) {
        Json m = {{"model", "blinn_phong"}, {"base_color", {1, 1, 1}}, {"specular", 0.0}};
        if (withMap) m["normal_texture"] = "normal.png";
        return Json{{"models", {{{"shape", "plane"}, {"rotation", {-90, 0, 0}}, {"scale", 2.0}, {"material", m}}}},
                    {"lights", {{{"type", "directional"}, {"direction", {0, 0, 1}}, {"intensity", 1.0}}}},
                    {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                    {"render", {{"ambient", 0.0}}},
                    {"camera", {{"position", {0, 0, -2.5}}, {"target", {0, 0, 0}}, {"fov", 40.0}}}};
    };
    Rendered flat = renderDoc(doc(false), 64, 64, dir.path);
    Rendered mapped = renderDoc(doc(true), 64, 64, dir.path);
    // Where does each half of the plane land? The plane's u runs along world +X... find it from
    // the geometry: sample points at u = 0.25 and u = 0.75 on the plane.
    glm::mat4 vp = flat.proj * flat.view;
    for (float u : {0.25f, 0.75f}) {
        // plane vertex (x, 0, z) with uv = (x + 0.5, z + 0.5), rotated -90° about X: z -> y
        glm::vec3 world =
            glm::vec3(glm::rotate(glm::mat4(1), glm::radians(-90.0f), glm::vec3(1, 0, 0)) * glm::vec4((u - 0.5f) * 2.0f, 0, 0.0f, 1));
        glm::vec3 px = projectToPixel(vp, world, 64, 64);
        float a = hdrAt(flat.frame.hdr, int(px.x), int(px.y)).r, b = hdrAt(mapped.frame.hdr, int(px.x), int(px.y)).r;
        EXPECT_NEAR(a, 1.0f, 0.02f) << "flat plane faces the light";
        if (u < 0.5f) EXPECT_NEAR(b, a, 0.02f) << "flat part of the map shades like no map";
        else EXPECT_NEAR(b, 0.8f, 0.03f) << "tilted part: N·L = 0.8";
    }
}

TEST_F(ScenePasses, ShadowFallsWhereGeometrySays) {
    Json doc = {{"models",
                 {{{"shape", "box"},
                   {"scale", {10, 0.1, 10}},
                   {"position", {0, -0.05, 0}},
                   {"material", {{"base_color", {0.8, 0.8, 0.8}}, {"roughness", 0.9}}}},
                  {{"shape", "box"}, {"position", {0, 1.5, 0}}, {"scale", 1.0}}}},
                {"lights", {{{"type", "directional"}, {"direction", {0, -1, 0}}, {"intensity", 3.0}, {"shadow", true}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", 0.0}, {"shadow_map_size", 512}}},
                {"camera", {{"position", {0, 6, -6}}, {"target", {0, 0, 0}}, {"fov", 50.0}}}};
    Rendered r = renderDoc(doc, 96, 96);
    glm::mat4 vp = r.proj * r.view;
    // On the floor inside the box's shadow (and visible past the box from this camera) vs. outside it.
    glm::vec3 shadowPx = projectToPixel(vp, {0.0f, 0.0f, 0.45f}, 96, 96);
    glm::vec3 litPx = projectToPixel(vp, {2.5f, 0.0f, 0.45f}, 96, 96);
    float inShadow = hdrAt(r.frame.hdr, int(shadowPx.x), int(shadowPx.y)).r;
    float lit = hdrAt(r.frame.hdr, int(litPx.x), int(litPx.y)).r;
    EXPECT_GT(lit, 0.3f);
    EXPECT_LT(inShadow, 0.1f * lit);
}
