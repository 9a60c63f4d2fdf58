// render.geometry: the visibility path (raster of ids + material resolve) and the compute path
// give the G-buffer path's image; texture mips from the resolve's analytic derivatives match the
// hardware's; what a path cannot take is refused with a line naming the setting.
#include <cmath>

#include "analysis/metrics.h"
#include "core/file.h"
#include "render/scene_gpu.h"
#include "render/visibility.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

class GeometryPaths : public GpuTest {};

Json withGeometry(Json doc, const char* geometry) {
    doc["render"]["geometry"] = geometry;
    return doc;
}

// The scene passes' image (no post effects) by two paths, as PSNR of the 8-bit images.
double psnrBetween(const Json& doc, const char* a, const char* b, uint32_t w, uint32_t h, const std::filesystem::path& dir = {}) {
    Rendered ra = renderDoc(withGeometry(doc, a), w, h, dir), rb = renderDoc(withGeometry(doc, b), w, h, dir);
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

TEST_F(GeometryPaths, VisibilityWithSsaaGivesTheGBufferPathsImage) {
    Json doc = demoSceneDocument();
    doc["render"]["aa"] = "ssaa";
    EXPECT_GT(psnrBetween(doc, "gbuffer", "visibility", 96, 54), 45.0);
}

// A plane tilted to grazing under a one-texel checkerboard: the far part reads coarse mips (grey),
// the near part fine ones. The resolve's derivatives must pick the mips the hardware picks: the
// two images agree, and both are far from the mip-0 image (which stays black and white).
TEST_F(GeometryPaths, TextureMipsFromAnalyticDerivativesMatchTheHardware) {
    TempDir dir;
    Image checker;
    checker.width = checker.height = 256;
    checker.u8.resize(256 * 256 * 4);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            uint8_t v = ((x + y) & 1) ? 255 : 0;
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
    Rendered hw = renderDoc(withGeometry(doc, "gbuffer"), 128, 96, dir.path), vis = renderDoc(withGeometry(doc, "visibility"), 128, 96, dir.path);
    double diff = meanRgbError(hw.frame.ldr, vis.frame.ldr);
    // The far plane (rows 57-65: 5 to 10 units away at grazing angles) is an even grey in the
    // hardware's image, its mips averaged; the near rows still show the checks.
    auto spread = [&](const Image& img, int y0, int y1) {
        double s = 0, s2 = 0;
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 16; x < 112; ++x, ++n) {
                double v = ldrAt(img, x, y).g;
                s += v, s2 += v * v;
            }
        return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
    };
    RecordProperty("mean_rgb_difference", std::to_string(diff));
    EXPECT_LT(spread(hw.frame.ldr, 57, 66), 0.08) << "the far plane must read averaged mips for this test to mean anything";
    EXPECT_GT(spread(hw.frame.ldr, 84, 90), 0.2) << "the near plane must read fine mips";
    EXPECT_LT(spread(vis.frame.ldr, 57, 66), 0.08) << "the resolve's far plane reads too fine a mip";
    EXPECT_GT(spread(vis.frame.ldr, 84, 90), 0.2) << "the resolve's near plane reads too coarse a mip";
    EXPECT_LT(diff, 0.02);
}

TEST_F(GeometryPaths, PathsThatCannotTakeMsaaAreRefusedNamingTheSetting) {
    Json doc = withGeometry(demoSceneDocument(), "visibility");
    doc["render"]["aa"] = "msaa";
    std::string e = errorOf([&] { renderDoc(doc, 32, 18); });
    EXPECT_NE(e.find("render.geometry"), std::string::npos) << e;
}

TEST_F(GeometryPaths, ASceneBeyondThe32BitIdIsRefused) {
    render::SceneGpu g;
    g.drawnTriangles = uint64_t(UINT32_MAX) - 1;
    EXPECT_EQ(errorOf([&] { render::checkIdBudget(g); }), "");
    g.drawnTriangles = uint64_t(UINT32_MAX);
    std::string e = errorOf([&] { render::checkIdBudget(g); });
    EXPECT_NE(e.find("32-bit id"), std::string::npos) << e;
}
