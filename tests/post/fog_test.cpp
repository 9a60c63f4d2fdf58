// Fog: a surface at distance d behind uniform fog keeps exp(-density·d) of its light (each column
// of the test image at another distance); with a height falloff the transmittance matches the
// optical depth integrated numerically along each pixel's ray (independent of the shader's closed
// form, which fogTransmittance mirrors on the CPU); `start`, `max_opacity` and the sky setting.
#include "post/fog.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class Fog : public GpuTest {};

namespace {

constexpr uint32_t kFogW = 64, kFogH = 16;
constexpr float kFogNear = 0.1f, kFogFocal = 1.2f;

// The pixel's view ray as the shader forms it (ndc / P, z = -1) for P00 = P11 = kFogFocal.
glm::vec3 rayOf(uint32_t x, uint32_t y) {
    glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(kFogW, kFogH) * 2.0f - 1.0f;
    return {ndc.x / kFogFocal, ndc.y / kFogFocal, -1.0f};
}

float distanceOf(uint32_t x) { return 2.0f + 1.5f * float(x); }  // metres, per column; 0 = sky

// Black surfaces at distanceOf(x) (column 0: the sky), white fog; returns the fogged image.
std::vector<float> fogged(const post::FogSettings& s, float cameraY, bool skyColumn = false) {
    std::vector<float> depth(size_t(kFogW) * kFogH);
    for (uint32_t y = 0; y < kFogH; ++y)
        for (uint32_t x = 0; x < kFogW; ++x)
            depth[size_t(y) * kFogW + x] = skyColumn && x == 0 ? 0.0f : kFogNear * glm::length(rayOf(x, y)) / distanceOf(x);
    gpu::Context& ctx = context();
    gpu::ImageDesc d{VK_FORMAT_R32_SFLOAT, kFogW, kFogH};
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image depthImage(ctx, d);
    gpu::uploadImage(ctx, depthImage, {reinterpret_cast<const uint8_t*>(depth.data()), depth.size() * 4});
    gpu::ImageDesc e{VK_FORMAT_R32G32B32A32_SFLOAT};
    e.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image env(ctx, e);
    const float texel[4] = {0, 0, 0, 1};
    gpu::uploadImage(ctx, env, {reinterpret_cast<const uint8_t*>(texel), sizeof(texel)});
    post::FogSettings settings = s;
    settings.enabled = true;
    settings.color = glm::vec3(1.0f);
    return runEffect(
        uniformImage(kFogW, kFogH, glm::vec3(0.0f)), kFogW, kFogH,
        [&](post::PostContext& pc, graph::ResourceId r) { return post::addFog(pc, r, settings); }, 1, 0,
        [&](graph::RenderGraph& g, post::FrameInputs& f) {
            f.depth = g.import("depth", depthImage, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
            f.proj = glm::mat4(0.0f);
            f.proj[0][0] = f.proj[1][1] = kFogFocal;
            f.proj[2][3] = -1.0f;
            f.proj[3][2] = kFogNear;  // reversed Z, infinite far plane: depth = near / -z
            f.invView = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, cameraY, 0.0f));
            f.envMap = env.view();
        });
}

// The optical depth from `start` to `d` along a ray of world-y slope v from height y0, by the
// midpoint rule.
double numericDepth(const post::FogSettings& s, double d, double v, double y0) {
    const int n = 4000;
    double L = std::max(d - s.start, 0.0), sum = 0;
    for (int i = 0; i < n; ++i) {
        double t = s.start + (i + 0.5) * L / n;
        sum += s.density * std::exp(-s.heightFalloff * (y0 + v * t - s.height));
    }
    return sum * L / n;
}

}  // namespace

TEST_F(Fog, UniformFogLeavesExpMinusDensityTimesDistance) {
    post::FogSettings s;
    s.density = 0.05f;
    std::vector<float> img = fogged(s, 0.0f);
    for (uint32_t x = 0; x < kFogW; ++x) {
        float want = 1.0f - std::exp(-s.density * distanceOf(x));
        for (uint32_t y : {0u, kFogH / 2, kFogH - 1}) EXPECT_NEAR(rgbAt(img, kFogW, x, y).r, want, 2e-3f) << "column " << x << " row " << y;
    }
}

TEST_F(Fog, HeightFogMatchesTheIntegratedOpticalDepth) {
    post::FogSettings s;
    s.density = 0.2f;
    s.heightFalloff = 0.5f;
    s.height = 1.0f;
    s.start = 1.5f;
    const float cameraY = 2.0f;
    std::vector<float> img = fogged(s, cameraY);
    for (uint32_t y = 0; y < kFogH; y += 3)
        for (uint32_t x = 0; x < kFogW; x += 7) {
            glm::vec3 dir = glm::normalize(rayOf(x, y));
            double t = std::exp(-numericDepth(s, distanceOf(x), dir.y, cameraY));
            EXPECT_NEAR(post::fogTransmittance(s, distanceOf(x), dir.y, cameraY), t, 1e-5) << "CPU closed form";
            EXPECT_NEAR(rgbAt(img, kFogW, x, y).r, 1.0 - t, 2e-3) << "pixel " << x << "," << y;
        }
}

TEST_F(Fog, MaxOpacityCapsItAndTheSkyIsLeftUnlessAsked) {
    post::FogSettings s;
    s.density = 1.0f;
    s.maxOpacity = 0.4f;
    std::vector<float> img = fogged(s, 0.0f, true);
    EXPECT_NEAR(rgbAt(img, kFogW, 0, kFogH / 2).r, 0.0f, 1e-4f) << "the sky column is not fogged";
    EXPECT_NEAR(rgbAt(img, kFogW, kFogW - 1, kFogH / 2).r, 0.4f, 2e-3f) << "far surfaces: at most max_opacity";
    s.sky = true;
    s.skyDistance = 3.0f;
    s.maxOpacity = 1.0f;
    img = fogged(s, 0.0f, true);
    EXPECT_NEAR(rgbAt(img, kFogW, 0, kFogH / 2).r, 1.0f - std::exp(-3.0f), 2e-3f) << "the sky as if at sky_distance";
}
