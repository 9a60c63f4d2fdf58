// The frame's memory: numeric settings apply without rebuilding the graph, per-frame parameters
// carry the previous camera, the projection's jitter moves the image by exactly that many
// pixels, and auto exposure adapts by the real frame time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "post/bloom.h"
#include "post/tonemap.h"
#include "render/renderer.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

class Frame : public test::GpuTest {};

double meanAbsDiff(const Image& a, const Image& b) {
    double sum = 0.0;
    for (size_t i = 0; i < a.u8.size(); ++i) sum += std::abs(int(a.u8[i]) - int(b.u8[i]));
    return sum / double(a.u8.size());
}

// A 64×36 frame whose display image comes back to the host.
render::FrameRequest smallFrameReadBack() {
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    req.readLdr = true;
    return req;
}

}  // namespace

TEST_F(Frame, NumericSettingsApplyWithoutRebuildingTheGraph) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    render::FrameResult before = r.render(req);
    ASSERT_EQ(r.graphBuilds(), 1u);
    r.postSettings().get<post::BloomSettings>().intensity = 0.8f;  // ten times the default
    r.postSettings().get<post::TonemapSettings>().exposure = 1.0f;
    render::FrameResult brighter = r.render(req);
    EXPECT_EQ(r.graphBuilds(), 1u) << "a numeric setting rebuilt the graph";
    EXPECT_GT(meanAbsDiff(before.ldr, brighter.ldr), 5.0) << "the new values did not apply";
    // Assigned as the viewer's --set does, a whole new settings value: still no rebuild.
    Json post = post::writeChainSettings(r.postSettings());
    post["fxaa"]["subpixel"] = 0.25;
    r.postSettings() = post::readChainSettings(post, "test");
    r.render(req);
    EXPECT_EQ(r.graphBuilds(), 1u);
    // What shapes the graph does rebuild it.
    r.postSettings().get<post::BloomSettings>().variant = post::BloomVariant::gaussian;
    r.render(req);
    EXPECT_EQ(r.graphBuilds(), 2u);
    r.postSettings().setEnabled("ssr", false);
    r.render(req);
    EXPECT_EQ(r.graphBuilds(), 3u);
}

TEST_F(Frame, ParametersCarryThePreviousCameraAndKnowWhenThereIsNone) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    render::FrameRequest req;
    req.width = 32;
    req.height = 18;
    Camera a = scene.camera, b = scene.camera;
    b.position += glm::vec3(0.5f, 0.0f, 0.0f);
    req.camera = a;
    r.render(req);
    EXPECT_FALSE(r.frameInputs().params.hasPrevious) << "the first frame has no previous one";
    glm::mat4 viewA = r.frameInputs().view, projA = r.frameInputs().params.projUnjittered;
    req.camera = b;
    req.jitter = {0.25f, -0.25f};
    req.frameTime = 0.125f;
    r.render(req);
    const post::FrameParams& p = r.frameInputs().params;
    EXPECT_TRUE(p.hasPrevious);
    EXPECT_EQ(p.index, 1u);
    EXPECT_FLOAT_EQ(p.dt, 0.125f);
    EXPECT_EQ(p.prevView, viewA);
    EXPECT_EQ(p.prevProj, projA);
    EXPECT_NE(r.frameInputs().view, viewA);
    EXPECT_NE(r.frameInputs().proj, p.projUnjittered) << "the jitter is in proj, not in projUnjittered";
    req.width = 48;  // a new size: what was before is not this frame's previous
    r.render(req);
    EXPECT_FALSE(r.frameInputs().params.hasPrevious);
}

TEST_F(Frame, JitterMovesTheImageByThatManyPixels) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    post::applyEffectList(r.postSettings(), "tonemap");  // no neighbourhood effects
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    Image still = r.render(req).ldr;
    for (glm::ivec2 d : {glm::ivec2(1, 0), glm::ivec2(0, 1), glm::ivec2(-2, 1)}) {
        req.jitter = glm::vec2(d);
        Image moved = r.render(req).ldr;
        double diff = 0.0, unmoved = 0.0;
        int n = 0;
        for (int y = 4; y < 32; ++y)
            for (int x = 4; x < 60; ++x) {
                for (int c = 0; c < 3; ++c) {
                    int m = moved.u8[(size_t(y + d.y) * 64 + size_t(x + d.x)) * 4 + size_t(c)],
                        s = still.u8[(size_t(y) * 64 + size_t(x)) * 4 + size_t(c)];
                    diff += std::abs(m - s);
                    unmoved += std::abs(int(moved.u8[(size_t(y) * 64 + size_t(x)) * 4 + size_t(c)]) - s);
                }
                ++n;
            }
        EXPECT_LT(diff / n, 0.5) << "jitter (" << d.x << ", " << d.y << "): pixel (x, y) went to (x + dx, y + dy)";
        EXPECT_GT(unmoved / n, 2.0 * diff / n + 1.0) << "the image did move";
    }
}

TEST_F(Frame, AutoExposureAdaptsByTheRealFrameTime) {
    // Exponential adaptation composes: one frame of 0.5 s lands where 30 frames of 1/60 s do.
    Scene scene = loadScene("demo", {"render.aa=none", "tonemap.exposure_mode=auto"});
    render::FrameRequest req;
    req.width = 48;
    req.height = 27;
    render::Renderer slow(test::context(), test::compiler(), scene);
    Image first = slow.render(req).ldr;
    Image after30 = first;
    for (int i = 1; i < 30; ++i) after30 = slow.render(req).ldr;
    render::Renderer once(test::context(), test::compiler(), scene);
    req.frameTime = 0.5f;
    Image halfSecond = once.render(req).ldr;
    EXPECT_GT(meanAbsDiff(first, after30), 3.0) << "30 frames adapt visibly";
    EXPECT_LT(meanAbsDiff(halfSecond, after30), 0.6) << "one 0.5 s frame adapts as far as 30 of 1/60 s";
}

// The frame's time is its passes' without the copy to the host, which is timed apart (the viewer
// presents instead of reading back, and bench reports both).
TEST_F(Frame, TheReadbackIsTimedApartFromTheFrame) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    const render::FrameRequest req = smallFrameReadBack();
    render::FrameResult f = r.render(req);
    double others = 0, readback = -1;
    for (const graph::PassTiming& t : f.timings) {
        if (t.name == render::kReadbackPass) readback = t.ms;
        else others += t.ms;
    }
    ASSERT_GE(readback, 0.0) << "the frame read its image back";
    EXPECT_DOUBLE_EQ(f.readbackMs, readback);
    EXPECT_NEAR(f.gpuMs, others, 1e-9 * std::max(1.0, others));
    EXPECT_EQ(f.ldr.u8.size(), size_t(64 * 36 * 4));
}

// render()'s host side, in its four steps: each measured, none negative, and together no more
// than the call's own wall time (bench reports them beside the GPU's time).
TEST_F(Frame, HostTimesAreTheStepsOfTheCall) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    const render::FrameRequest req = smallFrameReadBack();
    r.render(req);  // builds the graph
    auto t0 = std::chrono::steady_clock::now();
    render::FrameResult f = r.render(req);
    double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto& h = f.host;
    for (double v : {h.prepareMs, h.recordMs, h.waitMs, h.copyMs}) EXPECT_GE(v, 0.0);
    EXPECT_GT(h.recordMs, 0.0) << "a frame's commands take time to record";
    EXPECT_GT(h.waitMs, 0.0);
    EXPECT_LE(h.prepareMs + h.recordMs + h.waitMs + h.copyMs, wall + 1e-6);
}
