// The fused per-pixel pass: grading, vignette and film grain run as one pass give what running
// them one after the other gives, and the chain fuses consecutive pointwise effects (one pass in
// the frame's timings, named after all of them) but not effects of other kinds.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "post/film_grain.h"
#include "post/grading.h"
#include "post/vignette.h"
#include "render/renderer.h"
#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class Pointwise : public GpuTest {};

TEST_F(Pointwise, FusedStepsEqualTheStepsOneAfterAnother) {
    const uint32_t w = 64, h = 36;
    std::vector<float> img;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) img.insert(img.end(), {float(x) / w, float(y) / h, 0.5f, 1.0f});
    post::SettingsOf<post::GradingSettings> grading;
    grading.value.enabled = true;
    grading.value.saturation = 0.6f;
    grading.value.contrast = 1.3f;
    grading.value.temperature = 5000.0f;
    post::SettingsOf<post::VignetteSettings> vignette;
    vignette.value.enabled = true;
    post::SettingsOf<post::FilmGrainSettings> grain;
    grain.value.enabled = true;
    std::vector<float> fused = runPointwise(img, w, h, {{"grading", &grading}, {"vignette", &vignette}, {"film_grain", &grain}}, 3);
    std::vector<float> apart = runPointwise(img, w, h, {{"grading", &grading}}, 3);
    apart = runPointwise(apart, w, h, {{"vignette", &vignette}}, 3);
    apart = runPointwise(apart, w, h, {{"film_grain", &grain}}, 3);
    // The separate passes round to half floats between steps: 2^-11 each.
    for (size_t i = 0; i < fused.size(); ++i) ASSERT_NEAR(fused[i], apart[i], 3.0f / 2048.0f) << "value " << i;
    std::vector<float> plain = runPointwise(img, w, h, {{"grading", &grading}}, 3);
    double differ = 0;
    for (size_t i = 0; i < fused.size(); ++i) differ += std::abs(fused[i] - plain[i]);
    EXPECT_GT(differ / double(fused.size()), 0.005) << "vignette and grain changed the image";
}

TEST_F(Pointwise, TheChainFusesConsecutivePointwiseEffectsIntoOnePass) {
    Scene scene = parseScene(demoSceneDocument(), "");
    render::Renderer r(context(), compiler(), scene);
    for (const char* e : {"grading", "vignette", "film_grain"}) r.postSettings().setEnabled(e, true);
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    render::FrameResult f = r.render(req);
    std::vector<std::string> names;
    for (const graph::PassTiming& t : f.timings) names.push_back(t.name);
    auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
    EXPECT_TRUE(has("grading+vignette+film_grain")) << fmt::format("{}", fmt::join(names, ", "));
    EXPECT_FALSE(has("vignette"));
    r.postSettings().setEnabled("vignette", false);  // the other two still fuse around the gap
    f = r.render(req);
    names.clear();
    for (const graph::PassTiming& t : f.timings) names.push_back(t.name);
    EXPECT_TRUE(has("grading+film_grain")) << fmt::format("{}", fmt::join(names, ", "));
}
