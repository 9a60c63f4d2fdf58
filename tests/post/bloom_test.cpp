// Bloom: a bright pixel spreads into a symmetric halo; the energy added stays within a stated
// bound; the two variants at matched settings give halos of matching width.
#include "post/bloom.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "asset/image.h"
#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

constexpr uint32_t W = 96, H = 96;

// Black image with a 2×2 block of value `v` at the centre.
std::vector<float> spot(float v) {
    std::vector<float> img(W * H * 4, 0.0f);
    for (uint32_t y = H / 2 - 1; y <= H / 2; ++y)
        for (uint32_t x = W / 2 - 1; x <= W / 2; ++x)
            for (int c = 0; c < 3; ++c) img[(y * W + x) * 4 + uint32_t(c)] = v;
    for (size_t i = 3; i < img.size(); i += 4) img[i] = 1.0f;
    return img;
}

std::vector<float> bloom(const post::BloomSettings& s, const std::vector<float>& in) {
    return runEffect(in, W, H, [&](post::PostContext& pc, graph::ResourceId r) { return post::addBloom(pc, r, s); });
}

double total(const std::vector<float>& img) {
    double t = 0;
    for (size_t i = 0; i < img.size(); i += 4) t += img[i];
    return t;
}

float at(const std::vector<float>& img, int x, int y) { return img[(size_t(y) * W + size_t(x)) * 4]; }

// RMS distance from the spot's centre of the light outside the spot itself (the halo).
double haloWidth(const std::vector<float>& out) {
    double m = 0, m2 = 0;
    for (int y = 0; y < int(H); ++y)
        for (int x = 0; x < int(W); ++x) {
            double dx = x + 0.5 - W / 2.0, dy = y + 0.5 - H / 2.0, r2 = dx * dx + dy * dy;
            if (r2 < 2.0) continue;
            m += at(out, x, y);
            m2 += at(out, x, y) * r2;
        }
    return std::sqrt(m2 / m);
}

void expectSymmetricHalo(const std::vector<float>& out, const char* variant, std::initializer_list<int> distances) {
    for (int d : distances) {
        int c = int(W / 2);
        float r = at(out, c + d, c - 1), l = at(out, c - 1 - d, c - 1);  // mirror about the spot's centre
        float u = at(out, c - 1, c - 1 - d), dn = at(out, c - 1, c + d);
        EXPECT_GT(r, 1e-3f) << variant << ": light spreads " << d << " px";
        EXPECT_NEAR(l, r, 0.05f * r + 1e-4f) << variant << " left/right at " << d;
        EXPECT_NEAR(u, r, 0.05f * r + 1e-4f) << variant << " up/right at " << d;
        EXPECT_NEAR(dn, r, 0.05f * r + 1e-4f) << variant << " down/right at " << d;
    }
}

}  // namespace

class Bloom : public GpuTest {};

TEST_F(Bloom, GaussianSpreadsSymmetricallyAndAddsItsIntensity) {
    post::BloomSettings s;
    s.variant = post::BloomVariant::gaussian;
    s.threshold = 0.7f;  // the thesis's
    s.intensity = 1.0f;  // the thesis's: added at weight 1
    s.gaussian.iterations = 2;
    std::vector<float> in = spot(50.0f), out = bloom(s, in);
    expectSymmetricHalo(out, "gaussian", {1, 2, 4});
    // The blur's weights sum to 0.9998 per pass (the thesis's 9 taps): the energy added is the
    // bright-pass energy times intensity, within 1%.
    double added = total(out) - total(in);
    EXPECT_NEAR(added, total(in) * s.intensity, 0.01 * total(in));
}

TEST_F(Bloom, PyramidSpreadsSymmetricallyAndConservesEnergy) {
    post::BloomSettings s;
    s.variant = post::BloomVariant::pyramid;
    s.threshold = 0.0f;
    s.pyramid.knee = 0.0f;
    s.intensity = 0.5f;
    s.pyramid.levels = 5;
    std::vector<float> in = spot(50.0f), out = bloom(s, in);
    expectSymmetricHalo(out, "pyramid", {3, 6, 10});
    // An energy-conserving blend: never more light than came in; the Karis average on the first
    // level damps a tiny bright spot, so some is lost, but not most.
    EXPECT_LE(total(out), total(in) * 1.01);
    EXPECT_GE(total(out), total(in) * 0.5);
}

TEST_F(Bloom, VariantsAtMatchedSettingsHaveMatchingWidth) {
    for (int levels : {3, 4}) {
        post::BloomSettings p;
        p.variant = post::BloomVariant::pyramid;
        p.threshold = 0.0f;
        p.pyramid.knee = 0.0f;
        p.pyramid.levels = levels;
        post::BloomSettings g = post::matchedGaussian(p);
        double wp = haloWidth(bloom(p, spot(50.0f))), wg = haloWidth(bloom(g, spot(50.0f)));
        EXPECT_NEAR(wg / wp, 1.0, 0.2) << levels << " levels: pyramid " << wp << " px, gaussian " << wg << " px";
    }
}

TEST_F(Bloom, NothingBelowThresholdBlooms) {
    post::BloomSettings s;
    s.variant = post::BloomVariant::gaussian;
    s.threshold = 0.7f;
    std::vector<float> in = spot(0.5f), out = bloom(s, in);
    EXPECT_NEAR(total(out), total(in), 1e-3);
}

TEST_F(Bloom, LensDirtScalesTheHaloByOnePlusIntensityTimesDirt) {
    // Dirt: the left half white, the right half black. The gaussian composite adds the halo b·I,
    // with dirt b·I·(1 + D·dirt): twice as much on the left for D = 1, the same on the right.
    Image dirt;
    dirt.width = int(W), dirt.height = int(H);  // texel for pixel: the edge is sharp
    dirt.u8.assign(size_t(W) * H * 4, 255);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = W / 2; x < W; ++x)
            for (uint32_t c = 0; c < 3; ++c) dirt.u8[(y * W + x) * 4 + c] = 0;
    std::filesystem::path file = std::filesystem::temp_directory_path() / ("afterglow-dirt-" + std::to_string(::getpid()) + ".png");
    writePng(file, dirt);
    post::BloomSettings s;
    s.variant = post::BloomVariant::gaussian;
    s.threshold = 0.5f;
    std::vector<float> in = spot(50.0f), clean = bloom(s, in);
    s.dirt.intensity = 1.0f;
    s.dirt.texture.path = file.string();
    std::vector<float> dirty = bloom(s, in);
    // Two pixels left and right of the spot, off the dirt's middle edge (bilinear there).
    const int y = H / 2;
    for (int dx : {3, 5}) {
        float left = at(clean, W / 2 - 1 - dx, y), right = at(clean, W / 2 + dx, y);
        ASSERT_GT(left, 1e-3f) << "the halo reaches " << dx << " px";
        EXPECT_NEAR(at(dirty, W / 2 - 1 - dx, y) / left, 2.0f, 0.02f) << dx;
        EXPECT_NEAR(at(dirty, W / 2 + dx, y) / right, 1.0f, 0.02f) << dx;
    }
    s.dirt.intensity = 0.0f;
    EXPECT_EQ(bloom(s, in), clean) << "no intensity, no dirt";
    std::filesystem::remove(file);
}

TEST_F(Bloom, ProceduralLensDirtIsTheSameEveryTimeAndNotFlat) {
    std::vector<uint8_t> a = post::proceduralLensDirt(128, 72), b = post::proceduralLensDirt(128, 72);
    EXPECT_EQ(a, b);
    int lo = 255, hi = 0;
    for (size_t i = 0; i < a.size(); i += 4) lo = std::min(lo, int(a[i])), hi = std::max(hi, int(a[i]));
    EXPECT_LE(lo, 10) << "clean glass between the smudges";
    EXPECT_GT(hi, 100) << "smudges stand out from the film";
}
