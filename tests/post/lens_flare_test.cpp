// The screen-space lens flare (`lens_flare.variant = screen`) on the demo from several cameras:
// the flare layer (the image with the flare minus the image without) adds at most the bright
// pass's energy times the intensity, and is smooth: no blocks, no hard-edged colour bands.
// (The defect: default settings covered the frame in saturated red, green and blue blocks where
// the demo's emissive panels were in view; the old tests only checked that ghosts existed.)
#include "post/lens_flare.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

class LensFlareScreen : public GpuTest {};

constexpr int kFlareW = 160, kFlareH = 90;

float luma(glm::vec3 c) { return glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)); }

struct FlareLayer {
    double energy = 0;      // sum of the layer's luminance
    double brightPass = 0;  // sum of max(luminance - threshold, 0) of the image without the flare
    double roughness = 0;   // sum of squared neighbour differences / sum of squares (1/px²)
    double negative = 0;    // luminance the flare took away (must be none)
};

FlareLayer measure(const Image& off, const Image& on, float threshold) {
    FlareLayer m;
    std::vector<glm::vec3> f(size_t(kFlareW) * kFlareH);
    for (int y = 0; y < kFlareH; ++y)
        for (int x = 0; x < kFlareW; ++x) {
            glm::vec3 a = hdrAt(off, x, y), b = hdrAt(on, x, y);
            f[size_t(y) * kFlareW + x] = b - a;
            m.brightPass += std::max(luma(a) - threshold, 0.0f);
            m.energy += luma(b - a);
            m.negative += std::max(-luma(b - a), 0.0f);
        }
    double diff = 0, sq = 0;
    for (int y = 0; y + 1 < kFlareH; ++y)
        for (int x = 0; x + 1 < kFlareW; ++x) {
            glm::vec3 c = f[size_t(y) * kFlareW + x], r = f[size_t(y) * kFlareW + x + 1], d = f[size_t(y + 1) * kFlareW + x];
            diff += glm::dot(c - r, c - r) + glm::dot(c - d, c - d);
            sq += glm::dot(c, c);
        }
    m.roughness = sq > 0 ? diff / sq : 0.0;
    return m;
}

}  // namespace

TEST_F(LensFlareScreen, AddsBoundedSmoothLightFromSeveralCameras) {
    const std::vector<glm::vec3> cameras = {{0, 2.2f, -10}, {0, 3, -10}, {0, 4, -9}, {2, 3, -8}, {-3, 1.5f, -7}};
    // The demo is loaded once (its models and sky are most of a render's time here); each image
    // is the first frame of a renderer of its own.
    Json doc = demoSceneDocument();
    doc["render"] = {{"aa", "none"}};
    doc["post"] = {{"ssr", {{"enabled", false}}}, {"bloom", {{"enabled", false}}}, {"fxaa", {{"enabled", false}}}};
    Scene scene = parseScene(doc, "");
    for (glm::vec3 cam : cameras) {
        scene.camera.position = cam;
        scene.post["lens_flare"] = {{"enabled", false}};
        Rendered off = renderScene(scene, kFlareW, kFlareH, true);
        scene.post["lens_flare"] = {{"enabled", true}, {"variant", "screen"}};
        Rendered on = renderScene(scene, kFlareW, kFlareH, true);
        post::LensFlareSettings defaults;
        FlareLayer m = measure(off.frame.hdr, on.frame.hdr, defaults.screen.threshold);
        std::string at = fmt::format("camera ({}, {}, {}): energy {:.1f}, bright pass {:.1f}, roughness {:.4f}", cam.x, cam.y, cam.z,
                                     m.energy, m.brightPass, m.roughness);
        RecordProperty(fmt::format("camera_{}_{}_{}", cam.x, cam.y, cam.z), at);
        EXPECT_GT(m.brightPass, 0.0) << at << ": bright panels in view";
        EXPECT_GT(m.energy, 0.01 * defaults.intensity * m.brightPass) << at << ": the flare shows";
        EXPECT_LE(m.energy, defaults.intensity * m.brightPass) << at << ": at most intensity x the bright pass";
        EXPECT_LT(m.roughness, 0.05) << at << ": smooth (blocks have hard edges)";
        EXPECT_LT(m.negative, 1e-3 * m.energy + 1e-6) << at;
    }
}
