// Chromatic aberration: the image centre is unchanged, a grey image stays grey, and toward the
// edge the red and blue images of a spot separate by the configured amount scaled by the spot's
// distance from the centre (corner = the full amount).
#include "post/chromatic_aberration.h"

#include <cmath>

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class ChromaticAberration : public GpuTest {};

namespace {

constexpr uint32_t kW = 128, kH = 72;

std::vector<float> aberrate(const std::vector<float>& img, float amount, int samples) {
    post::ChromaticAberrationSettings s;
    s.enabled = true;
    s.amount = amount;
    s.samples = samples;
    return runEffect(img, kW, kH, [&](post::PostContext& pc, graph::ResourceId r) { return post::addChromaticAberration(pc, r, s); });
}

std::vector<float> spotAt(uint32_t cx, uint32_t cy) {
    std::vector<float> img = uniformImage(kW, kH, glm::vec3(0.0f));
    for (uint32_t y = cy - 1; y <= cy + 1; ++y)
        for (uint32_t x = cx - 1; x <= cx + 1; ++x)
            for (int c = 0; c < 3; ++c) img[(size_t(y) * kW + x) * 4 + size_t(c)] = 1.0f;
    return img;
}

// The x of channel c's centroid.
double centroidX(const std::vector<float>& img, int c) {
    double sum = 0, wsum = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            double v = img[(size_t(y) * kW + x) * 4 + size_t(c)];
            sum += v * (x + 0.5), wsum += v;
        }
    return sum / wsum;
}

}  // namespace

TEST_F(ChromaticAberration, CentreUnchangedAndGreyStaysGrey) {
    std::vector<float> spot = spotAt(kW / 2, kH / 2);
    std::vector<float> out = aberrate(spot, 6.0f, 3);
    // The spot's centre pixel is 0.5 px from the image centre: it moves by at most 6·0.5/73.4 px.
    glm::vec3 c = rgbAt(out, kW, kW / 2, kH / 2);
    EXPECT_GT(c.r, 0.95f);
    EXPECT_GT(c.b, 0.95f);
    std::vector<float> grey = aberrate(uniformImage(kW, kH, glm::vec3(0.3f)), 6.0f, 7);
    for (size_t i = 0; i < grey.size(); i += 4) ASSERT_NEAR(grey[i], grey[i + 2], 1e-3f) << "pixel " << i / 4;
}

TEST_F(ChromaticAberration, ChannelsSeparateByTheAmountScaledByDistance) {
    const uint32_t cx = kW - 12, cy = kH / 2;
    const float amount = 8.0f;
    for (int samples : {3, 8}) {
        std::vector<float> out = aberrate(spotAt(cx, cy), amount, samples);
        double r = centroidX(out, 0), b = centroidX(out, 2);
        double fromCentre = (cx + 0.5) - kW / 2.0, halfDiagonal = 0.5 * std::hypot(double(kW), double(kH));
        // Sample t (0 red .. 1 blue) is displaced by (t - 1/2)·amount·distance/half diagonal; each
        // channel's image sits at its hat-weighted mean t (3 samples: exactly 0 and 1).
        double tr = 0, wr = 0, tb = 0, wb = 0;
        for (int k = 0; k < samples; ++k) {
            double t = double(k) / (samples - 1);
            tr += std::max(0.0, 1 - 2 * t) * t, wr += std::max(0.0, 1 - 2 * t);
            tb += std::max(0.0, 2 * t - 1) * t, wb += std::max(0.0, 2 * t - 1);
        }
        double want = (tb / wb - tr / wr) * amount * fromCentre / halfDiagonal;
        EXPECT_NEAR(b - r, want, 0.3) << samples << " samples: blue outward of red";
    }
}
