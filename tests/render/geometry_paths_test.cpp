// render.geometry: the visibility path (raster of ids + material resolve) and the compute path
// give the G-buffer path's image; texture mips from the resolve's analytic derivatives match the
// hardware's; what a path cannot take is refused with a line naming the setting.
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <set>

#include "analysis/metrics.h"
#include "core/file.h"
#include "core/math.h"
#include "render/scene_gpu.h"
#include "render/visibility.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

class GeometryPaths : public GpuTest {};

// `doc` drawn by `geometry`, with `aa` (the demo's own is 4× MSAA).
Json withGeometry(Json doc, const char* geometry, const char* aa = "none") {
    doc["render"]["geometry"] = geometry;
    doc["render"]["aa"] = aa;
    return doc;
}

// The scene passes' image (no post effects) by two paths, as PSNR of the 8-bit images.
double psnrBetween(const Json& doc, const char* a, const char* b, uint32_t w, uint32_t h, const char* aa = "none") {
    Rendered ra = renderDoc(withGeometry(doc, a, aa), w, h), rb = renderDoc(withGeometry(doc, b, aa), w, h);
    return analysis::psnr(ra.frame.ldr, rb.frame.ldr);
}

Json clearCoatScene() {
    return {{"models", {{{"path", "/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf"}}}},
            {"lights", {{{"type", "directional"}, {"direction", {-0.3, -0.5, -1}}, {"intensity", 2.0}}}},
            {"camera", {{"position", {0, 0, 14}}, {"target", {0, 0, 0}}, {"fov", 45.0}}}};
}

}  // namespace

TEST_F(GeometryPaths, VisibilityGivesTheGBufferPathsImageOnTheDemo) {
    double p = psnrBetween(demoSceneDocument(), "gbuffer", "visibility", 192, 108);
    RecordProperty("psnr_db", std::to_string(p));
    EXPECT_GT(p, 45.0);
}

TEST_F(GeometryPaths, VisibilityGivesTheGBufferPathsImageOnATexturedNormalMappedGltf) {
    double p = psnrBetween(clearCoatScene(), "gbuffer", "visibility", 192, 108);
    RecordProperty("psnr_db", std::to_string(p));
    EXPECT_GT(p, 45.0);
}

TEST_F(GeometryPaths, VisibilityWithMsaaGivesTheGBufferPathsImage) {
    for (const char* doc : {"demo", "gltf"}) {
        double p =
            psnrBetween(std::string(doc) == "demo" ? demoSceneDocument() : clearCoatScene(), "gbuffer", "visibility", 96, 54, "msaa");
        RecordProperty(std::string("psnr_db_") + doc, std::to_string(p));
        EXPECT_GT(p, 45.0) << doc;
    }
}

TEST_F(GeometryPaths, ComputeGivesTheGBufferPathsImage) {
    for (const char* doc : {"demo", "gltf"}) {
        double p = psnrBetween(std::string(doc) == "demo" ? demoSceneDocument() : clearCoatScene(), "gbuffer", "compute", 96, 54);
        RecordProperty(std::string("psnr_db_") + doc, std::to_string(p));
        EXPECT_GT(p, 45.0) << doc;
    }
}

TEST_F(GeometryPaths, VisibilityWithSsaaGivesTheGBufferPathsImage) {
    EXPECT_GT(psnrBetween(demoSceneDocument(), "gbuffer", "visibility", 96, 54, "ssaa"), 45.0);
}

// A plane seen at grazing angles under a checkerboard of 4-texel squares: the far part reads coarse mips (grey),
// the near part fine ones. The resolve's derivatives must pick the mips the hardware picks: the
// two images agree, and both are far from the mip-0 image (which stays black and white).
TEST_F(GeometryPaths, TextureMipsFromAnalyticDerivativesMatchTheHardware) {
    TempDir dir;
    Image checker;
    checker.width = checker.height = 256;
    checker.u8.resize(256 * 256 * 4);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            uint8_t v = ((x / 4 + y / 4) & 1) ? 255 : 0;
            uint8_t* p = &checker.u8[size_t(y * 256 + x) * 4];
            p[0] = p[1] = p[2] = v;
            p[3] = 255;
        }
    writePng(dir.path / "checker.png", checker);
    Json doc = {{"models",
                 {{{"shape", "plane"},
                   {"scale", 8.0},
                   {"material", {{"model", "blinn_phong"}, {"base_color_texture", "checker.png"}, {"specular", 0.0}}}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", 1.0}}},
                {"camera", {{"position", {0, 0.3, 6}}, {"target", {0, 0.3, -4}}, {"fov", 20.0}}}};
    Rendered hw = renderDoc(withGeometry(doc, "gbuffer"), 128, 96, dir.path);
    Rendered vis = renderDoc(withGeometry(doc, "visibility"), 128, 96, dir.path);
    // Per row, how much of the checks survive (the standard deviation of the row's values): a
    // function of the mip the row reads, 0 once the mips have averaged them to grey. Rows 57-65
    // lie 5 to 10 units away at grazing angles, rows 80-87 2 to 3 units.
    auto spread = [&](const Image& img, int y) {
        double s = 0, s2 = 0;
        for (int x = 16; x < 112; ++x) {
            double v = ldrAt(img, x, y).g;
            s += v, s2 += v * v;
        }
        return std::sqrt(std::max(0.0, s2 / 96 - (s / 96) * (s / 96)));
    };
    double worst = 0;
    for (int y = 57; y < 88; ++y) worst = std::max(worst, std::abs(spread(hw.frame.ldr, y) - spread(vis.frame.ldr, y)));
    RecordProperty("worst_row_spread_difference", std::to_string(worst));
    EXPECT_LT(spread(hw.frame.ldr, 60), 0.08) << "the far plane must read averaged mips for this test to mean anything";
    EXPECT_GT(spread(hw.frame.ldr, 85), 0.2) << "the near plane must read fine mips";
    EXPECT_LT(worst, 0.05) << "the resolve reads other mips than the hardware on some row";
}

// The compute rasterizer's per-sample coverage and depth (4×, lavapipe's one multisampled storage
// count) through the resolve's per-sample surfaces: the G-buffer path's MSAA image.
TEST_F(GeometryPaths, ComputeWithMsaaGivesTheGBufferPathsImage) {
    for (const char* doc : {"demo", "gltf"}) {
        double p = psnrBetween(std::string(doc) == "demo" ? demoSceneDocument() : clearCoatScene(), "gbuffer", "compute", 96, 54, "msaa");
        RecordProperty(std::string("psnr_db_") + doc, std::to_string(p));
        EXPECT_GT(p, 45.0) << doc;
    }
}

// The raster paths skip instances whose box lies outside the view (the compute path culls its
// clusters on the GPU): a box ahead is kept, one behind the camera, beyond the sides or past the
// far plane is not, and one the camera stands in is kept.
TEST(GeometryCulling, BoxesOutsideTheViewAreSkipped) {
    glm::mat4 proj = perspectiveReversedZ(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 100.0f);
    glm::mat4 view = viewMatrix({0, 0, 0}, {0, 0, -1});
    auto at = [&](glm::vec3 c) { return proj * view * glm::translate(glm::mat4(1.0f), c); };
    const glm::vec3 lo(-0.5f), hi(0.5f);
    EXPECT_TRUE(render::boxInFrustum(at({0, 0, -5}), lo, hi));
    EXPECT_TRUE(render::boxInFrustum(at({0, 0, 0}), lo, hi));
    EXPECT_TRUE(render::boxInFrustum(at({4.5f, 0, -5}), lo, hi)) << "partly inside the right edge";
    EXPECT_FALSE(render::boxInFrustum(at({0, 0, 5}), lo, hi)) << "behind the camera";
    EXPECT_FALSE(render::boxInFrustum(at({20, 0, -5}), lo, hi)) << "beyond the right edge";
    EXPECT_FALSE(render::boxInFrustum(at({0, -20, -5}), lo, hi)) << "below";
    EXPECT_FALSE(render::boxInFrustum(at({0, 0, -200}), lo, hi)) << "past the far plane";
}

// The debug view shows the visibility buffer's ids (an integer image) as a colour per triangle,
// on both paths that make one: many distinct colours where geometry is, black where the sky is.
TEST_F(GeometryPaths, DebugViewShowsTheTriangleIds) {
    for (const char* path : {"visibility", "compute"}) {
        Scene scene = parseScene(withGeometry(demoSceneDocument(), path), {});
        render::Renderer r(context(), compiler(), scene);
        render::FrameRequest req;
        req.width = 96;
        req.height = 54;
        req.debugView = "visibility.id";
        Image img = r.render(req).ldr;
        std::set<uint32_t> colours;
        for (int y = 30; y < 54; ++y)
            for (int x = 0; x < 96; ++x) {
                const uint8_t* p = &img.u8[size_t(y * 96 + x) * 4];
                colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
            }
        EXPECT_GT(colours.size(), 20u) << path << ": the lower half holds many triangles";
        EXPECT_EQ(ldrAt(img, 2, 1), glm::vec3(0.0f)) << path << ": the sky has no triangle";
    }
}

// The compute path also draws SSR's back faces and the planar reflection's mirrored view (its
// clip plane clipped against in the rasterizer, as the G-buffer pass's clip distance does): with
// SSR on, the frame still equals the G-buffer path's. The demo plus a box sunk halfway through
// the floor, whose lower half the mirrored view must leave out (drawn, it would stand in the
// reflection above the floor).
TEST_F(GeometryPaths, ComputeGivesTheGBufferPathsReflections) {
    Json doc = demoSceneDocument();
    doc["models"].push_back({{"shape", "box"}, {"position", {0.6, 0.0, -1.4}}, {"rotation", {25.0, 35.0, 10.0}}, {"scale", 0.6}});
    double p = 0;
    Image frames[2];
    for (int k = 0; k < 2; ++k) {
        Scene s = parseScene(withGeometry(doc, k == 0 ? "gbuffer" : "compute"), {});
        ASSERT_TRUE(s.render.planarReflection) << "the demo draws its floor's planar reflection";
        frames[k] = renderEffects(s, 128, 72, "ssr");
    }
    p = analysis::psnr(frames[0], frames[1]);
    RecordProperty("psnr_db", std::to_string(p));
    EXPECT_GT(p, 40.0);
}

// The compute rasterizer has no alpha test: an alpha-masked material would be drawn solid, so
// render.geometry = compute is refused naming the setting and the material.
TEST_F(GeometryPaths, ComputeRefusesAlphaMaskedMaterialsNamingThem) {
    Json doc = {{"models", {{{"shape", "box"}}, {{"shape", "sphere"}, {"material", {{"alpha_mask", true}}}}}},
                {"camera", {{"position", {0, 0, -4}}, {"target", {0, 0, 0}}}}};
    std::string e = errorOf([&] { renderDoc(withGeometry(doc, "compute"), 32, 18); });
    EXPECT_NE(e.find("render.geometry"), std::string::npos) << e;
    EXPECT_NE(e.find("models[1]#sphere"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_NO_THROW(renderDoc(withGeometry(doc, "visibility"), 32, 18));
}
