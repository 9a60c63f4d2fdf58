// The accumulation references of the study's camera part (app/lens_study.h): the sheared views of
// the depth-of-field reference keep the focus plane pixel-exact while what is behind it blurs;
// both references converge (64 renders against 256 differ by less than a bound); the disk
// samples are uniform in area.
#include <cmath>

#include "analysis/metrics.h"
#include "app/lens_study.h"
#include "post/chain.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

class LensReference : public GpuTest {};

namespace {

constexpr uint32_t kW = 96, kH = 60;

// A red box whose front face is 4.5 m from the camera (the focus distance), a
// (striped) far wall 25 m away, a grey floor; f/0.05 (0.58 m): the wall's circle is ~4 px across.
Json sceneDoc() {
    Json models = Json::array({
        {{"shape", "box"}, {"position", {0, 1, 0}}, {"material", {{"base_color", {0.8, 0.1, 0.1}}, {"roughness", 1.0}}}},
        {{"shape", "plane"}, {"scale", 40}, {"material", {{"base_color", {0.4, 0.4, 0.4}}, {"roughness", 1.0}}}},
    });
    for (int i = -6; i <= 6; ++i)
        models.push_back({{"shape", "box"},
                          {"position", {1.6 * i, 3.0, 20.0}},
                          {"scale", {0.8, 6.0, 0.2}},
                          {"material", {{"base_color", {0.9, 0.9, 0.9}}, {"roughness", 1.0}}}});
    return {{"models", models},
            {"lights", {{{"type", "directional"}, {"direction", {0.2, -1, 0.4}}, {"intensity", 2}}}},
            {"environment", {{"color", {0.1, 0.15, 0.3}}}},
            {"camera", {{"position", {0, 1, -5}}, {"target", {0, 1, 0}}, {"focus_distance", 4.5}, {"aperture", 0.05}}}};
}

struct Fixture {
    Scene scene = parseScene(sceneDoc(), "");
    render::Renderer renderer{context(), compiler(), scene};
    Fixture() { post::applyEffectList(renderer.postSettings(), "none"); }
    float aperture() const { return scene.camera.lens.apertureDiameter(); }
    Image dof(int n) {
        return study::accumulateDepthOfField(renderer, scene.camera, aperture(), scene.camera.lens.focusDistance, kW, kH, n);
    }
};

double meanAbsDiff(const Image& a, const Image& b, double& worst) {
    double sum = 0;
    worst = 0;
    for (size_t i = 0; i < a.f32.size(); ++i) {
        if (i % 4 == 3) continue;
        double d = std::abs(double(a.f32[i]) - b.f32[i]);
        sum += d;
        worst = std::max(worst, d);
    }
    return sum / (double(a.f32.size()) * 0.75);
}

}  // namespace

TEST_F(LensReference, DiskSamplesAreUniformInArea) {
    const int n = 256;
    int inner = 0;
    glm::vec2 mean{0.0f};
    for (int i = 0; i < n; ++i) {
        glm::vec2 p = study::diskSample(i, n);
        ASSERT_LE(glm::length(p), 1.0f);
        inner += glm::length(p) < std::sqrt(0.5f);
        mean += p / float(n);
    }
    EXPECT_NEAR(inner, n / 2, 2);  // half the area, half the points
    EXPECT_LT(glm::length(mean), 0.01f);
}

// The box's front face is at the focus distance: its pixels are the pinhole's in every sheared
// view (to rounding and the view-dependent specular); the far stripes blur into their mean.
TEST_F(LensReference, ShearedViewsKeepTheFocusPlaneAndBlurTheRest) {
    Fixture f;
    render::FrameRequest req;
    req.width = kW;
    req.height = kH;
    req.readHdr = true;
    Image pinhole = f.renderer.render(req).hdr;
    Image blurred = f.dof(64);
    size_t onBox = 0, boxChanged = 0;
    double stripeContrastPinhole = 0, stripeContrastBlurred = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            glm::vec3 p = hdrAt(pinhole, int(x), int(y)), b = hdrAt(blurred, int(x), int(y));
            if (p.r > 2.0f * p.g && p.r > 0.05f) {  // red: the box
                ++onBox;
                boxChanged += glm::length(p - b) > 0.02f * glm::length(p) + 1e-3f;
            }
        }
    // The stripes: a row at the wall's height above the box, where nothing else is.
    const int row = int(0.3f * kH);
    for (uint32_t x = 1; x < kW; ++x) {
        stripeContrastPinhole += std::abs(hdrAt(pinhole, int(x), row).g - hdrAt(pinhole, int(x) - 1, row).g);
        stripeContrastBlurred += std::abs(hdrAt(blurred, int(x), row).g - hdrAt(blurred, int(x) - 1, row).g);
    }
    ASSERT_GT(onBox, 100u);
    EXPECT_LE(boxChanged, onBox / 50) << "of " << onBox << " box pixels";
    EXPECT_LT(stripeContrastBlurred, 0.3 * stripeContrastPinhole);
}

// 64 renders against 256: the mean difference is a small fraction of the image's values, and
// far under what depth of field changes.
TEST_F(LensReference, TheDepthOfFieldReferenceConverges) {
    Fixture f;
    Image a = f.dof(64), b = f.dof(256);
    render::FrameRequest req;
    req.width = kW;
    req.height = kH;
    req.readHdr = true;
    Image pinhole = f.renderer.render(req).hdr;
    double worst = 0, worstBlur = 0;
    double converged = meanAbsDiff(a, b, worst), blur = meanAbsDiff(pinhole, b, worstBlur);
    EXPECT_LT(converged, 0.1 * blur);
    EXPECT_LT(converged, 0.005);
}

TEST_F(LensReference, TheMotionBlurReferenceConverges) {
    Fixture f;
    const Camera start = f.scene.camera;
    // The camera slides right at 15 m/s: with a 1/30 s shutter, 0.5 m of motion (8 px at the box).
    auto cameraAt = [&](float t) {
        Camera c = start;
        c.position.x += 15.0f * t;
        c.target.x += 15.0f * t;
        return c;
    };
    Image a = study::accumulateMotionBlur(f.renderer, f.scene, cameraAt, 0.0f, 1.0f / 30.0f, kW, kH, 64);
    Image b = study::accumulateMotionBlur(f.renderer, f.scene, cameraAt, 0.0f, 1.0f / 30.0f, kW, kH, 256);
    render::FrameRequest req;
    req.width = kW;
    req.height = kH;
    req.readHdr = true;
    req.camera = start;
    Image still = f.renderer.render(req).hdr;
    double worst = 0, worstBlur = 0;
    double converged = meanAbsDiff(a, b, worst), blur = meanAbsDiff(still, b, worstBlur);
    EXPECT_GT(blur, 0.005) << "the motion blurred the image";
    EXPECT_LT(converged, 0.1 * blur);
}
