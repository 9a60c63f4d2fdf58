// Vignette: 1 at the centre, radially symmetric, never brighter outward, the configured amount at
// the corners, and round in pixels at roundness 1 (equal distances along x and y darken alike).
#include "post/vignette.h"

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class Vignette : public GpuTest {};

namespace {

constexpr uint32_t kVignetteW = 96, kVignetteH = 54;

std::vector<float> vignetteOfWhite(const post::VignetteSettings& s) {
    post::SettingsOf<post::VignetteSettings> settings(s);
    settings.value.enabled = true;
    return runPointwise(uniformImage(kVignetteW, kVignetteH, glm::vec3(1.0f)), kVignetteW, kVignetteH, {{"vignette", &settings}});
}

}  // namespace

TEST_F(Vignette, OneAtTheCentreSymmetricMonotonicAndTheAmountAtTheCorners) {
    post::VignetteSettings s;
    s.midPoint = 0.3f;
    s.feather = 0.5f;
    s.intensity = 0.6f;
    std::vector<float> img = vignetteOfWhite(s);
    EXPECT_NEAR(rgbAt(img, kVignetteW, kVignetteW / 2, kVignetteH / 2).r, 1.0f, 1e-3f);
    for (uint32_t y = 0; y < kVignetteH; ++y)
        for (uint32_t x = 0; x < kVignetteW; ++x) {
            float v = rgbAt(img, kVignetteW, x, y).r;
            EXPECT_NEAR(v, rgbAt(img, kVignetteW, kVignetteW - 1 - x, y).r, 1e-3f) << x << "," << y;
            EXPECT_NEAR(v, rgbAt(img, kVignetteW, x, kVignetteH - 1 - y).r, 1e-3f) << x << "," << y;
        }
    // Outward along the row, the column and the diagonal through the centre: never brighter.
    for (uint32_t i = 1; i < kVignetteW / 2; ++i)
        EXPECT_LE(rgbAt(img, kVignetteW, kVignetteW / 2 + i, kVignetteH / 2).r,
                  rgbAt(img, kVignetteW, kVignetteW / 2 + i - 1, kVignetteH / 2).r + 1e-4f);
    for (uint32_t i = 1; i < kVignetteH / 2; ++i) {
        EXPECT_LE(rgbAt(img, kVignetteW, kVignetteW / 2, kVignetteH / 2 + i).r,
                  rgbAt(img, kVignetteW, kVignetteW / 2, kVignetteH / 2 + i - 1).r + 1e-4f);
        uint32_t x = kVignetteW / 2 + i * kVignetteW / kVignetteH, px = kVignetteW / 2 + (i - 1) * kVignetteW / kVignetteH;
        EXPECT_LE(rgbAt(img, kVignetteW, x, kVignetteH / 2 + i).r, rgbAt(img, kVignetteW, px, kVignetteH / 2 + i - 1).r + 1e-4f);
    }
    // The corner pixel's centre is just inside distance 1: the full amount, within a pixel's worth.
    EXPECT_NEAR(rgbAt(img, kVignetteW, 0, 0).r, 1.0f - s.intensity, 0.02f);
}

TEST_F(Vignette, RoundnessOneIsACircleInPixels) {
    post::VignetteSettings s;
    s.midPoint = 0.1f;
    s.feather = 0.6f;
    s.intensity = 1.0f;
    s.roundness = 1.0f;
    std::vector<float> round = vignetteOfWhite(s);
    // 20 px right of the centre and 20 px below it: the same darkening.
    float right = rgbAt(round, kVignetteW, kVignetteW / 2 + 20, kVignetteH / 2).r,
          below = rgbAt(round, kVignetteW, kVignetteW / 2, kVignetteH / 2 + 20).r;
    EXPECT_NEAR(right, below, 0.01f);
    EXPECT_LT(right, 0.99f) << "20 px out is inside the falloff";
    s.roundness = 0.0f;  // the frame's shape: 20 px below is relatively further out than 20 px right
    std::vector<float> frame = vignetteOfWhite(s);
    EXPECT_LT(rgbAt(frame, kVignetteW, kVignetteW / 2, kVignetteH / 2 + 20).r,
              rgbAt(frame, kVignetteW, kVignetteW / 2 + 20, kVignetteH / 2).r - 0.02f);
}

TEST_F(Vignette, BlendsTowardItsColour) {
    post::VignetteSettings s;
    s.intensity = 1.0f;
    s.midPoint = 0.0f;
    s.feather = 0.5f;
    s.color = {1.0f, 0.0f, 0.0f};
    std::vector<float> img = vignetteOfWhite(s);
    glm::vec3 corner = rgbAt(img, kVignetteW, 0, 0);
    EXPECT_NEAR(corner.r, 1.0f, 1e-3f);
    EXPECT_LT(corner.g, 0.05f);
}
