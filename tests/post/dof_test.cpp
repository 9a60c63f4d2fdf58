// Depth of field on synthetic frames (an HDR image and a depth image at known view depths): a
// point at the focus distance stays sharp; an out-of-focus point spreads over the thin lens's
// circle of confusion (its diameter from the spread's second moment, 4σ, as for a uniform disk);
// an in-focus foreground keeps its silhouette in front of a blurred background; a blurred
// foreground spreads over the focus plane behind it; autofocus focuses on the depth under its
// point. Both variants.
#include "post/dof.h"

#include <fmt/format.h>

#include <cmath>

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

// Each variant, and the gather at full resolution.
struct DofCase {
    post::DofVariant variant;
    bool halfResolution = true;
};
class Dof : public GpuTest, public ::testing::WithParamInterface<DofCase> {};

namespace {

constexpr float kNear = 0.1f, kFocal = 1.5f;  // reversed Z, infinite far: depth = near / d
constexpr float kFocus = 1.0f;                // metres (the lenses are large: a small image)

struct Frame {
    uint32_t w, h;
    std::vector<float> hdr;
    std::vector<float> viewDepth;  // metres, per pixel
};

Frame frameOf(uint32_t w, uint32_t h, float depth) {
    return {w, h, uniformImage(w, h, glm::vec3(0.0f)), std::vector<float>(size_t(w) * h, depth)};
}

void setPixel(Frame& f, uint32_t x, uint32_t y, glm::vec3 c) {
    float* p = &f.hdr[(size_t(y) * f.w + x) * 4];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
}

void setLens(post::FrameInputs& f, float aperture) {
    f.proj = glm::mat4(0.0f);
    f.proj[0][0] = f.proj[1][1] = kFocal;
    f.proj[2][3] = -1.0f;
    f.proj[3][2] = kNear;
    f.lens.apertureDiameter = aperture;
    f.lens.focusDistance = kFocus;
}

std::vector<float> defocus(const Frame& in, post::DofSettings s, float aperture) {
    std::vector<float> depth(in.viewDepth.size());
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = kNear / in.viewDepth[i];
    gpu::Context& ctx = context();
    gpu::ImageDesc d{VK_FORMAT_R32_SFLOAT, in.w, in.h};
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image depthImage(ctx, d);
    gpu::uploadImage(ctx, depthImage, {reinterpret_cast<const uint8_t*>(depth.data()), depth.size() * 4});
    s.enabled = true;
    return runEffect(
        in.hdr, in.w, in.h, [&](post::PostContext& pc, graph::ResourceId r) { return post::addDof(pc, r, s); }, 1, 0,
        [&](graph::RenderGraph& g, post::FrameInputs& f) {
            f.depth = g.import("depth", depthImage, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
            setLens(f, aperture);
        });
}

post::DofSettings settingsOf(DofCase c) {
    post::DofSettings s;
    s.variant = c.variant;
    s.halfResolution = c.halfResolution;
    s.maxRadius = 0.3f;  // no clamp in these small images
    return s;
}

// The predicted radius (pixels) of a point at `depth` in an image `h` tall.
float predictedRadius(uint32_t h, float aperture, float depth) {
    post::FrameInputs f;
    f.height = h;
    setLens(f, aperture);
    post::DofSettings s;
    s.maxRadius = 1.0f;
    return std::abs(post::circleOfConfusion(f, s).radius(depth));
}

struct Spread {
    double energy = 0, diameterX = 0, diameterY = 0, within1px = 0;
};

// The red channel's spread about pixel (cx, cy).
Spread spreadOf(const std::vector<float>& img, uint32_t w, uint32_t h, uint32_t cx, uint32_t cy) {
    Spread s;
    double mx = 0, my = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double e = img[(size_t(y) * w + x) * 4];
            double dx = double(x) - cx, dy = double(y) - cy;
            s.energy += e;
            mx += e * dx * dx;
            my += e * dy * dy;
            if (std::abs(dx) <= 1 && std::abs(dy) <= 1) s.within1px += e;
        }
    s.diameterX = 4.0 * std::sqrt(mx / s.energy);
    s.diameterY = 4.0 * std::sqrt(my / s.energy);
    return s;
}

}  // namespace

TEST_P(Dof, APointAtTheFocusDistanceStaysSharp) {
    Frame f = frameOf(48, 48, kFocus);
    setPixel(f, 24, 24, glm::vec3(100.0f, 0, 0));
    std::vector<float> out = defocus(f, settingsOf(GetParam()), 0.05f);
    Spread s = spreadOf(out, f.w, f.h, 24, 24);
    EXPECT_NEAR(s.energy, 100.0, 1.0);
    EXPECT_GT(s.within1px / s.energy, 0.99);
}

// At several depths (both sides of the focus plane) and apertures the point's blur diameter is
// the thin lens's within 10%, and its energy is kept within 5%.
TEST_P(Dof, AnOutOfFocusPointSpreadsOverTheThinLensCircleOfConfusion) {
    struct Case {
        float aperture, depth;
    };
    for (Case c : {Case{0.4f, 3.0f}, Case{0.5f, 5.0f}, Case{0.2f, 0.5f}, Case{0.25f, 0.6f}}) {
        const uint32_t n = 80;
        float r = predictedRadius(n, c.aperture, c.depth);
        ASSERT_GT(r, 4.0f);
        ASSERT_LT(r, 16.0f);
        Frame f = frameOf(n, n, c.depth);
        setPixel(f, 40, 40, glm::vec3(100.0f, 0, 0));
        std::vector<float> out = defocus(f, settingsOf(GetParam()), c.aperture);
        Spread s = spreadOf(out, n, n, 40, 40);
        SCOPED_TRACE(::testing::Message() << "aperture " << c.aperture << " m, depth " << c.depth << " m, radius " << r << " px");
        RecordProperty(fmt::format("diameter_{}_{}", c.aperture, c.depth),
                       fmt::format("{:.2f} {:.2f} of {:.2f}", s.diameterX, s.diameterY, 2 * r));
        EXPECT_NEAR(s.energy, 100.0, 5.0);
        EXPECT_NEAR(s.diameterX, 2.0 * r, 0.1 * 2.0 * r);
        EXPECT_NEAR(s.diameterY, 2.0 * r, 0.1 * 2.0 * r);
    }
}

// The same point with the effect at aperture 0 (a pinhole): nothing spreads — the test above
// fails without the blur.
TEST_P(Dof, APinholeBlursNothing) {
    Frame f = frameOf(48, 48, 12.0f);
    setPixel(f, 24, 24, glm::vec3(100.0f, 0, 0));
    Spread s = spreadOf(defocus(f, settingsOf(GetParam()), 0.0f), f.w, f.h, 24, 24);
    EXPECT_GT(s.within1px / s.energy, 0.999);
}

// Left of column 47 a red surface at the focus distance, right of it a green checkerboard far
// behind (radius ~10 px): the red stays as it was, the background gains no red beyond two pixels
// from the edge, and the background is blurred.
TEST_P(Dof, AnInFocusForegroundKeepsItsSilhouette) {
    const uint32_t w = 96, h = 48, edge = 47;
    Frame f = frameOf(w, h, 30.0f);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            if (x < edge) {
                setPixel(f, x, y, {1.0f, 0, 0});
                f.viewDepth[size_t(y) * w + x] = kFocus;
            } else {
                setPixel(f, x, y, {0, ((x / 2 + y / 2) % 2) ? 4.0f : 0.0f, 0});
            }
        }
    ASSERT_GT(predictedRadius(h, 0.6f, 30.0f), 8.0f);
    std::vector<float> out = defocus(f, settingsOf(GetParam()), 0.6f);
    double fgError = 0, bgRed = 0, bgContrast = 0;
    for (uint32_t y = 12; y < h - 12; ++y) {
        for (uint32_t x = 4; x < edge; ++x) fgError = std::max(fgError, double(glm::length(rgbAt(out, w, x, y) - glm::vec3(1, 0, 0))));
        for (uint32_t x = edge + 2; x < w - 2; ++x) bgRed = std::max(bgRed, double(rgbAt(out, w, x, y).r));
        for (uint32_t x = edge + 16; x < w - 16; ++x) bgContrast = std::max(bgContrast, std::abs(double(rgbAt(out, w, x, y).g) - 2.0));
    }
    EXPECT_LT(fgError, 0.01);
    EXPECT_LT(bgRed, 0.02);
    EXPECT_LT(bgContrast, 0.6);  // the 0/4 checkerboard blurred toward its mean, 2
}

// Left of column 48 a red surface in front of the focus plane (radius ~8 px), right of it a
// green one at the focus distance: the red spreads over the green, about its radius far.
TEST_P(Dof, ABlurredForegroundSpreadsOverTheFocusPlane) {
    const uint32_t w = 96, h = 48, edge = 48;
    Frame f = frameOf(w, h, kFocus);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            setPixel(f, x, y, x < edge ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
            if (x < edge) f.viewDepth[size_t(y) * w + x] = 0.5f;
        }
    float r = predictedRadius(h, 0.45f, 0.5f);
    ASSERT_GT(r, 6.0f);
    std::vector<float> out = defocus(f, settingsOf(GetParam()), 0.45f);
    const uint32_t y = h / 2;
    EXPECT_GT(rgbAt(out, w, edge + 1, y).r, 0.2f);                 // spread over the sharp surface
    EXPECT_LT(rgbAt(out, w, edge + uint32_t(r) + 3, y).r, 0.02f);  // not beyond its circle
    EXPECT_GT(rgbAt(out, w, edge + uint32_t(r) + 3, y).g, 0.98f);  // the sharp surface beyond it
}

// Two surfaces at 2 m (left) and 8 m (right) with a checkerboard (radius ~3.6 px out of focus); autofocus on either keeps that
// one sharp and blurs the other.
TEST_P(Dof, AutofocusFocusesOnTheDepthUnderItsPoint) {
    const uint32_t w = 96, h = 32;
    Frame f = frameOf(w, h, 8.0f);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            setPixel(f, x, y, {0, ((x / 2 + y / 2) % 2) ? 1.0f : 0.0f, 0});
            if (x < w / 2) f.viewDepth[size_t(y) * w + x] = 2.0f;
        }
    auto contrast = [&](const std::vector<float>& img, uint32_t x0, uint32_t x1) {
        double lo = 1e9, hi = -1e9;
        for (uint32_t y = 10; y < h - 10; ++y)
            for (uint32_t x = x0; x < x1; ++x) {
                lo = std::min(lo, double(rgbAt(img, w, x, y).g));
                hi = std::max(hi, double(rgbAt(img, w, x, y).g));
            }
        return hi - lo;
    };
    post::DofSettings s = settingsOf(GetParam());
    s.autofocus = true;
    s.focusX = 0.25f;
    std::vector<float> left = defocus(f, s, 0.8f);
    s.focusX = 0.75f;
    std::vector<float> right = defocus(f, s, 0.8f);
    EXPECT_GT(contrast(left, 10, 38), 0.99);
    EXPECT_LT(contrast(left, 60, 86), 0.5);
    EXPECT_GT(contrast(right, 60, 86), 0.99);
    EXPECT_LT(contrast(right, 10, 38), 0.5);
}

INSTANTIATE_TEST_SUITE_P(Variants, Dof,
                         ::testing::Values(DofCase{post::DofVariant::gaussian}, DofCase{post::DofVariant::gather},
                                           DofCase{post::DofVariant::gather, false}),
                         [](const auto& i) {
                             return std::string(i.param.variant == post::DofVariant::gaussian ? "gaussian"
                                                : i.param.halfResolution                      ? "gather"
                                                                                              : "gather_full_resolution");
                         });
