// Film grain: zero mean (no bias in luminance), the configured standard deviation at mid grey,
// none at black and white with full response, identical for the same frame index and different
// between frames (unless not animated), and grains of `size` pixels (neighbours correlated).
#include "post/film_grain.h"

#include <cmath>

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class FilmGrain : public GpuTest {};

namespace {

constexpr uint32_t kW = 128, kH = 128;

std::vector<float> grain(const post::FilmGrainSettings& s, glm::vec3 grey, uint32_t frame) {
    post::SettingsOf<post::FilmGrainSettings> settings(s);
    settings.value.enabled = true;
    return runPointwise(uniformImage(kW, kH, grey), kW, kH, {{"film_grain", &settings}}, frame);
}

struct Stats {
    double mean = 0, sd = 0;
};
Stats stats(const std::vector<float>& img, float base) {
    Stats s;
    double n = double(img.size() / 4), sq = 0;
    for (size_t i = 0; i < img.size(); i += 4) s.mean += img[i] - base, sq += double(img[i] - base) * (img[i] - base);
    s.mean /= n;
    s.sd = std::sqrt(sq / n - s.mean * s.mean);
    return s;
}

}  // namespace

TEST_F(FilmGrain, ZeroMeanAndTheConfiguredDeviationAtMidGrey) {
    post::FilmGrainSettings s;
    s.intensity = 0.05f;
    s.size = 1.0f;
    Stats st = stats(grain(s, glm::vec3(0.5f), 0), 0.5f);
    // 16384 independent values of s.d. 0.05: the mean's s.d. is 0.0004; the half-float output
    // rounds by at most 2^-12 near 0.5.
    EXPECT_NEAR(st.mean, 0.0, 0.002);
    EXPECT_NEAR(st.sd, 0.05, 0.005);
}

TEST_F(FilmGrain, NoneAtBlackAndWhiteWithFullResponse) {
    post::FilmGrainSettings s;
    s.response = 1.0f;
    s.intensity = 0.2f;
    EXPECT_LT(stats(grain(s, glm::vec3(0.0f), 0), 0.0f).sd, 1e-4);
    EXPECT_LT(stats(grain(s, glm::vec3(1.0f), 0), 1.0f).sd, 1e-3);
}

TEST_F(FilmGrain, TheSameForOneFrameIndexAndDifferentBetweenFrames) {
    post::FilmGrainSettings s;
    std::vector<float> a = grain(s, glm::vec3(0.5f), 7), b = grain(s, glm::vec3(0.5f), 7), c = grain(s, glm::vec3(0.5f), 8);
    EXPECT_EQ(a, b);
    double differ = 0;
    for (size_t i = 0; i < a.size(); i += 4) differ += std::abs(a[i] - c[i]);
    EXPECT_GT(differ / double(kW * kH), 0.01) << "frame 8's grain is not frame 7's";
    s.animated = false;
    EXPECT_EQ(grain(s, glm::vec3(0.5f), 7), grain(s, glm::vec3(0.5f), 8));
}

TEST_F(FilmGrain, GrainsAreSizePixelsAcross) {
    auto neighbourCorrelation = [&](float size) {
        post::FilmGrainSettings s;
        s.size = size;
        std::vector<float> img = grain(s, glm::vec3(0.5f), 0);
        double num = 0, den = 0;
        for (uint32_t y = 0; y < kH; ++y)
            for (uint32_t x = 0; x + 1 < kW; ++x) {
                double a = rgbAt(img, kW, x, y).r - 0.5, b = rgbAt(img, kW, x + 1, y).r - 0.5;
                num += a * b, den += a * a;
            }
        return num / den;
    };
    EXPECT_LT(std::abs(neighbourCorrelation(1.0f)), 0.05) << "size 1: each pixel its own grain";
    EXPECT_GT(neighbourCorrelation(4.0f), 0.6) << "size 4: neighbours share grains";
}
