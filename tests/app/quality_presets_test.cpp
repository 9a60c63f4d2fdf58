// Quality presets (app/quality_presets.h): each applies to the demo and renders cleanly at what
// it says (the render size, the anti-aliasing, the shadow map, ambient occlusion), and --set still
// refines it.
#include "app/quality_presets.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {
class QualityPresets : public test::GpuTest {};

bool ran(const render::FrameResult& f, const std::string& pass) {
    return std::any_of(f.timings.begin(), f.timings.end(), [&](const graph::PassTiming& t) { return t.name == pass; });
}
}  // namespace

TEST_F(QualityPresets, EachRendersTheDemoAtWhatItSays) {
    struct Want {
        const char* preset;
        uint32_t renderWidth;  // of 64
        const char* aa;
        int shadowMapSize;
    };
    for (const Want& w : {Want{"low", 32, "none", 512}, Want{"medium", 48, "none", 1024}, Want{"high", 64, "none", 2048},
                          Want{"ultra", 64, "none", 4096}}) {
        Scene scene = loadScene("demo", app::presetOverrides(w.preset));
        EXPECT_EQ(nameOf(scene.render.aa), std::string(w.aa)) << w.preset;
        EXPECT_EQ(scene.render.shadowMapSize, w.shadowMapSize) << w.preset;
        render::Renderer r(test::context(), test::compiler(), scene);
        render::FrameRequest req;
        req.width = 64;
        req.height = 36;
        render::FrameResult f;
        for (int i = 0; i < 2; ++i) f = r.render(req);
        EXPECT_EQ(r.frameInputs().width, w.renderWidth) << w.preset;
        EXPECT_EQ(f.ldr.width, 64) << w.preset;
        EXPECT_TRUE(ran(f, "taa.resolve")) << w.preset << ": every preset anti-aliases with TAA";
        EXPECT_TRUE(ran(f, "ao.gtao")) << w.preset << ": every preset has GTAO";
        EXPECT_EQ(ran(f, "ao.upsample"), w.renderWidth < 64) << w.preset << ": half-resolution AO below high";
        EXPECT_FALSE(ran(f, "fxaa")) << w.preset;
    }
}

TEST(QualityPresetsList, UnknownNamesAreAnErrorAndSetRefinesAPreset) {
    EXPECT_EQ(test::errorOf([] { app::presetOverrides("max"); }), "--preset: no preset 'max' (have: low, medium, high, ultra)");
    std::vector<std::string> ov = app::presetOverrides("low");
    ov.push_back("render.resolution_scale=0.8");  // a --set after the preset
    EXPECT_FLOAT_EQ(loadScene("demo", ov).render.resolutionScale, 0.8f);
}
