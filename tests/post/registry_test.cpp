// The effect registry's promise: an effect defined only here, in a test file, and registered
// here, is read from JSON, toggled by --effects, placed by the chain's order checks, listed in
// the viewer's panel, run by the chain and rendered, with no other file knowing it.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/viewer_panel.h"
#include "post/chain.h"
#include "render/renderer.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

struct InvertSettings {
    bool enabled = true;
    float amount = 1.0f;  // 0: unchanged, 1: 1 - c

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("amount", amount, 0.0f, 1.0f);
    }
};

graph::ResourceId addInvert(post::PostContext& pc, graph::ResourceId ldr, const InvertSettings& s) {
    // The shader sits beside this file; an absolute path is taken as it is by the compiler.
    struct Push {
        uint32_t size[2];
        float amount;
    };
    const gpu::Pipeline& pipe = pc.pipelines.compute(
        {std::string(AFTERGLOW_SOURCE_DIR) + "/tests/post/invert_test.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    const InvertSettings* sp = &s;  // read when recorded: a new amount needs no graph rebuild
    return post::addFullscreenPass(pc, "invert_test", pipe, {ldr}, "invert_test.ldr", w, h, VK_FORMAT_R8G8B8A8_UNORM,
                                   post::pushWhenRecorded([sp, w, h] {
                                       return Push{{w, h}, sp->amount};
                                   }));
}

post::Effect invertEffect() {
    return post::makeEffect<InvertSettings>("invert_test", post::Stage::Display, "inverts display values (a test)", "", addInvert);
}

// A temporal effect: half this frame, half its own output of the previous frame.
struct EchoSettings {
    bool enabled = true;
    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
    }
};

graph::ResourceId addEcho(post::PostContext& pc, graph::ResourceId ldr, const EchoSettings&) {
    struct Push {
        uint32_t size[2];
        float mix;
    };
    const gpu::Pipeline& pipe = pc.pipelines.compute(
        {std::string(AFTERGLOW_SOURCE_DIR) + "/tests/post/echo_test.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    post::HistoryHandle history = post::readHistory(pc, "echo_test", w, h, VK_FORMAT_R8G8B8A8_UNORM);
    const bool* valid = history.valid;
    graph::ResourceId out = post::addFullscreenPass(pc, "echo_test", pipe, {ldr, history.previous}, "echo_test.ldr", w, h,
                                                    VK_FORMAT_R8G8B8A8_UNORM, post::pushWhenRecorded([valid, w, h] {
                                                        return Push{{w, h}, *valid ? 0.5f : 0.0f};
                                                    }));
    post::keepHistory(pc, "echo_test", history, out);
    return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

TEST(EffectRegistry, AnEffectRegisteredInATestIsReadToggledOrderedAndListed) {
    post::ScopedEffect invert(invertEffect());
    ASSERT_TRUE(has(post::effectNames(), "invert_test"));
    EXPECT_EQ(post::effectNames().back(), "invert_test") << "a display effect goes after the built-in ones";

    post::ChainSettings s = post::readChainSettings(Json::parse(R"({"invert_test": {"amount": 0.25}})"), "scene.json");
    EXPECT_FLOAT_EQ(s.get<InvertSettings>().amount, 0.25f);
    EXPECT_TRUE(s.enabled("invert_test"));
    EXPECT_EQ(post::writeChainSettings(s)["invert_test"], Json::parse(R"({"enabled": true, "amount": 0.25})"));
    EXPECT_EQ(errorOf([] { post::readChainSettings(Json::parse(R"({"invert_test": {"amout": 1}})"), "scene.json"); }),
              "scene.json: post.invert_test.amout: unknown field");
    EXPECT_EQ(errorOf([] { post::readChainSettings(Json::parse(R"({"invert_test": {"amount": 2}})"), "scene.json"); }),
              "scene.json: post.invert_test.amount: 2 is out of range [0, 1]");
    EXPECT_EQ(errorOf([] { post::readChainSettings(Json::parse(R"({"order": ["ssr", "invert_test", "tonemap"]})"), "scene.json"); }),
              "scene.json: post.order: 'invert_test' works on display values: it must come after tonemap");

    post::applyEffectList(s, "none");
    EXPECT_FALSE(s.enabled("invert_test"));
    post::applyEffectList(s, "tonemap,invert_test");
    EXPECT_TRUE(s.enabled("invert_test") && s.enabled("tonemap") && !s.enabled("bloom"));

    std::vector<std::string> labels;
    for (const view::EffectSection& e : view::effectSections(s, "B: ")) labels.push_back(e.label);
    EXPECT_TRUE(has(labels, "B: invert_test")) << "the split's panel lists it";
    EXPECT_EQ(labels.size(), post::effects().size());
}

TEST(EffectRegistry, RefusesANameTwiceAndASecondToneMapper) {
    const size_t builtIn = post::effects().size();
    EXPECT_EQ(errorOf([] { post::registerEffect(post::makeEffect<InvertSettings>("bloom", post::Stage::Hdr, "", "", addInvert)); }),
              "effect registry: effect 'bloom': registered twice");
    EXPECT_EQ(errorOf([] { post::registerEffect(post::makeEffect<InvertSettings>("tm2", post::Stage::Tonemap, "", "", addInvert)); }),
              "effect registry: effect 'tm2': the chain has one tone mapper ('tonemap')");
    EXPECT_EQ(errorOf([] { post::registerEffect(post::makeEffect<InvertSettings>("x", post::Stage::Hdr, "", "variant", addInvert)); }),
              "effect registry: effect 'x': its settings have no choice 'variant'");
    EXPECT_EQ(post::effects().size(), builtIn) << "nothing was added";
}

TEST(EffectRegistry, SelectVariantSetsEachVariantOfEveryEffect) {
    // Until this test, a variant chosen through its choice's key (no selectVariant of its own) was
    // written to a temporary of the visit and left the settings as they were.
    for (const post::Effect& e : post::effects())
        for (const std::string& v : e.variants()) {
            post::ChainSettings s;
            s.setEnabled(e.name, false);
            post::selectVariant(e, s.at(e.name), v);
            Json written = post::writeChainSettings(s)[e.name];
            EXPECT_EQ(written[e.variantKey], v) << e.name;
            EXPECT_EQ(written["enabled"], true) << e.name;
        }
}

class EffectRegistryGpu : public GpuTest {};

TEST_F(EffectRegistryGpu, TheChainRunsARegisteredEffectAndItsPixelsShowIt) {
    post::ScopedEffect invert(invertEffect());
    Scene scene = parseScene(demoSceneDocument(), "");
    render::Renderer r(context(), compiler(), scene);
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    post::applyEffectList(r.postSettings(), "tonemap");
    render::FrameResult plain = r.render(req);
    post::applyEffectList(r.postSettings(), "tonemap,invert_test");
    render::FrameResult inverted = r.render(req);
    EXPECT_TRUE(std::any_of(inverted.timings.begin(), inverted.timings.end(), [](auto& t) { return t.name == "invert_test"; }));
    ASSERT_EQ(plain.ldr.u8.size(), inverted.ldr.u8.size());
    int worst = 0;
    long sum = 0;
    for (size_t i = 0; i < plain.ldr.u8.size(); ++i) {
        if (i % 4 == 3) continue;  // alpha
        worst = std::max(worst, std::abs(int(inverted.ldr.u8[i]) - (255 - int(plain.ldr.u8[i]))));
        sum += plain.ldr.u8[i];
    }
    EXPECT_LE(worst, 1) << "every channel c became 255 - c";
    EXPECT_GT(sum, 0) << "the plain frame is not black";
    r.postSettings().get<InvertSettings>().amount = 0.0f;
    render::FrameResult none = r.render(req);
    EXPECT_EQ(none.ldr.u8, plain.ldr.u8) << "amount 0 leaves the image";
}

TEST_F(EffectRegistryGpu, HistoryHoldsTheEffectsOutputOfThePreviousFrame) {
    Scene scene = parseScene(demoSceneDocument(), "");
    Camera a = scene.camera, b = scene.camera;
    b.position += glm::vec3(1.0f, 0.5f, 0.0f);
    render::FrameRequest req;
    req.width = 48;
    req.height = 27;
    // The two frames without the effect.
    render::Renderer plain(context(), compiler(), scene);
    post::applyEffectList(plain.postSettings(), "tonemap");
    req.camera = a;
    Image imgA = plain.render(req).ldr;
    req.camera = b;
    Image imgB = plain.render(req).ldr;

    post::ScopedEffect echo(
        post::makeEffect<EchoSettings>("echo_test", post::Stage::Display, "mixes in its previous output (a test)", "", addEcho));
    render::Renderer r(context(), compiler(), scene);
    post::applyEffectList(r.postSettings(), "tonemap,echo_test");
    req.camera = a;
    Image first = r.render(req).ldr;
    req.camera = b;
    Image second = r.render(req).ldr;
    int worstFirst = 0, worstSecond = 0;
    double moved = 0;
    for (size_t i = 0; i < imgA.u8.size(); ++i) {
        if (i % 4 == 3) continue;
        worstFirst = std::max(worstFirst, std::abs(int(first.u8[i]) - int(imgA.u8[i])));
        worstSecond = std::max(worstSecond, std::abs(2 * int(second.u8[i]) - int(imgA.u8[i]) - int(imgB.u8[i])));
        moved += std::abs(int(imgA.u8[i]) - int(imgB.u8[i]));
    }
    EXPECT_LE(worstFirst, 1) << "the first frame has no history: the image as it is";
    EXPECT_LE(worstSecond, 2) << "the second frame is half this frame, half the first";
    EXPECT_GT(moved / double(imgA.u8.size()), 2.0) << "the two cameras see different images";
    // A new size: the history is re-created and holds nothing yet.
    req.width = 40;
    render::FrameResult resized = r.render(req);
    plain.postSettings().setEnabled("tonemap", true);
    Image plainResized = plain.render(req).ldr;
    int worstResized = 0;
    for (size_t i = 0; i < plainResized.u8.size(); ++i)
        worstResized = std::max(worstResized, std::abs(int(resized.ldr.u8[i]) - int(plainResized.u8[i])));
    EXPECT_LE(worstResized, 1) << "after a resize the history is invalid and ignored";
}
