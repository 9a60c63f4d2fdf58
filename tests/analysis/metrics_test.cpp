// Metrics against hand-computed values on small images.
#include "analysis/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace afterglow;
using namespace afterglow::analysis;

namespace {

Image uniform(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
    Image img;
    img.width = w;
    img.height = h;
    for (int i = 0; i < w * h; ++i) img.u8.insert(img.u8.end(), {r, g, b, 255});
    return img;
}

}  // namespace

TEST(Metrics, IdenticalImages) {
    Image a = uniform(16, 16, 10, 120, 240);
    for (int i = 0; i < 16; ++i) a.u8[size_t(i * 37 % 1024)] = uint8_t(i * 13);  // some texture
    EXPECT_TRUE(std::isinf(psnr(a, a)));
    EXPECT_NEAR(ssim(a, a), 1.0, 1e-9);
    EXPECT_NEAR(flip(a, a).mean, 0.0, 1e-7);
}

TEST(Metrics, PsnrOfAKnownDifference) {
    // Every channel off by 51/255 = 0.2: MSE 0.04, PSNR = 10 log10(1/0.04) = 13.979 dB.
    EXPECT_NEAR(psnr(uniform(4, 4, 100, 100, 100), uniform(4, 4, 151, 151, 151)), 13.9794, 1e-3);
    // Only one of 4 pixels, one channel, off by 255: MSE = 1/12, PSNR = 10.7918 dB.
    Image a = uniform(2, 2, 0, 0, 0), b = a;
    b.u8[0] = 255;
    EXPECT_NEAR(psnr(a, b), 10.0 * std::log10(12.0), 1e-9);
}

TEST(Metrics, SsimOfUniformImagesIsTheLuminanceTerm) {
    // No variance: SSIM = (2 mu_x mu_y + C1) / (mu_x² + mu_y² + C1) with mu = 0.5 and 0.25
    // (in 8-bit: 127.5 is not representable, so use 102/255 = 0.4 and 51/255 = 0.2):
    // (2·0.4·0.2 + 1e-4) / (0.16 + 0.04 + 1e-4) = 0.1601 / 0.2001.
    EXPECT_NEAR(ssim(uniform(12, 12, 102, 102, 102), uniform(12, 12, 51, 51, 51)), 0.1601 / 0.2001, 1e-6);
}

namespace {

// SSIM straight from its definition (Wang et al. 2004, eqs. 13-15, with the 11×11 Gaussian
// window, sigma 1.5, normalised), averaged over the windows that lie wholly inside the image,
// as Wang et al.'s ssim_index.m ('valid') and scikit-image's structural_similarity
// (gaussian_weights=True, use_sample_covariance=False: it crops 5 pixels each side) do.
double ssimByDefinition(const Image& a, const Image& b) {
    auto luma = [](const Image& img, int x, int y) {
        const uint8_t* p = &img.u8[(size_t(y) * img.width + x) * 4];
        return (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
    };
    double wsum = 0, wgt[11][11];
    for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) wsum += wgt[j][i] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / (2 * 1.5 * 1.5));
    double total = 0;
    int count = 0;
    for (int cy = 5; cy < a.height - 5; ++cy)
        for (int cx = 5; cx < a.width - 5; ++cx) {
            double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
            for (int j = 0; j < 11; ++j)
                for (int i = 0; i < 11; ++i) {
                    double w = wgt[j][i] / wsum, x = luma(a, cx + i - 5, cy + j - 5), y = luma(b, cx + i - 5, cy + j - 5);
                    mx += w * x, my += w * y, sxx += w * x * x, syy += w * y * y, sxy += w * x * y;
                }
            double vx = sxx - mx * mx, vy = syy - my * my, cxy = sxy - mx * my, c1 = 1e-4, c2 = 9e-4;
            total += (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            ++count;
        }
    return total / count;
}

// Deterministic texture: a gradient with a hashed speckle.
Image textured(int w, int h, uint32_t seed) {
    Image img = uniform(w, h, 0, 0, 0);
    for (size_t i = 0; i < img.u8.size(); ++i)
        if (i % 4 != 3) img.u8[i] = uint8_t((i / 4 % size_t(w)) * 7 + (((uint32_t(i) + seed * 7919u) * 2654435761u) >> 26) * 3);
    return img;
}

}  // namespace

TEST(Metrics, SsimDropsTheBorderBandLikeTheReference) {
    // 24×20: 14×10 windows lie wholly inside; replicating borders and averaging the whole map
    // (the convention before) gave 0.9052 here, against the reference's 0.9077.
    Image a = textured(24, 20, 1), b = a, noise = textured(24, 20, 99);
    for (size_t i = 0; i < b.u8.size(); ++i) b.u8[i] = uint8_t((3 * a.u8[i] + noise.u8[i]) / 4);
    double reference = ssimByDefinition(a, b);
    EXPECT_NEAR(ssim(a, b), reference, 1e-6);  // pixels are read in single precision
    RecordProperty("ssim", std::to_string(reference));
    EXPECT_LT(reference, 0.99) << "the images differ enough for the test to mean something";
}

TEST(Metrics, FlipOfUniformImagesFollowsTheColourPipeline) {
    // Uniform images have no features, so FLIP is the redistributed HyAB colour error, computed
    // by hand from the published pipeline (sRGB → linear → XYZ → Hunt-adjusted L*a*b*, qc = 0.7,
    // cmax = HyAB(green, blue)^0.7 = 41.2761, pc = 0.4, pt = 0.95):
    //   black vs white: HyAB = 100, 100^0.7 = 25.1189 > 0.4·cmax → 0.95 + (25.1189 − 16.5104) /
    //   (41.2761 − 16.5104) · 0.05 = 0.96738.
    FlipResult bw = flip(uniform(24, 24, 0, 0, 0), uniform(24, 24, 255, 255, 255));
    EXPECT_NEAR(bw.mean, 0.96738, 2e-4);
    //   sRGB 0.5 vs 0.25 grey: L* 53.389 vs 26.983, (26.406)^0.7 = 9.9087 < 16.5104 →
    //   0.95 / 16.5104 · 9.9087 = 0.56906.
    FlipResult gg = flip(uniform(24, 24, 128, 128, 128), uniform(24, 24, 64, 64, 64));
    EXPECT_NEAR(gg.mean, 0.5705, 5e-3);  // 128/255 and 64/255 are a hair above 0.5 and 0.25
    for (float v : gg.map) EXPECT_NEAR(v, gg.mean, 1e-4) << "uniform in, uniform out";
}

TEST(Metrics, FlipSeesAnEdgeMoving) {
    // A vertical edge moved by one pixel: errors only along the edge.
    Image a = uniform(32, 16, 0, 0, 0), b = a;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
            uint8_t* pa = &a.u8[size_t(y * 32 + x) * 4];
            uint8_t* pb = &b.u8[size_t(y * 32 + x) * 4];
            if (x >= 16) pa[0] = pa[1] = pa[2] = 255;
            if (x >= 17) pb[0] = pb[1] = pb[2] = 255;
        }
    FlipResult f = flip(a, b);
    EXPECT_GT(f.map[8 * 32 + 16], 0.5f) << "at the moved column";
    EXPECT_LT(f.map[8 * 32 + 2], 0.01f) << "far from it";
    EXPECT_LT(f.map[8 * 32 + 30], 0.01f);
}

TEST(Metrics, MagmaEnds) {
    EXPECT_LT(glm::length(magma(0.0f)), 0.02f);
    EXPECT_NEAR(magma(1.0f).r, 0.99f, 0.02f);
    EXPECT_NEAR(magma(0.5f).r, 0.72f, 0.02f);
}
