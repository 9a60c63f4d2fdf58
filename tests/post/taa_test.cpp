// TAA (post/taa.h): facts about its pixels. A still scene accumulated over 32 jittered frames is
// closer to the frame supersampled 4×4 than MSAA 4× is; a thin bar moving over a busy background
// leaves no trail where depth says the history is another surface (and does leave one with that
// rejection off); upscaling from half the size converges near the full-size result; every
// combination of geometric and image-space anti-aliasing renders cleanly; bad settings are
// one-line errors.
#include "post/taa.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "asset/image.h"
#include "core/math.h"
#include "render/renderer.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

class Taa : public test::GpuTest {};

constexpr uint32_t kW = 64, kH = 48;

// Edges at many angles and a thin line: a rotated slab, a sphere and a tilted bar, emissive, in
// front of a dark sky.
Json edgeScene() {
    auto emissive = [](double r, double g, double b) { return Json{{"emissive", {r, g, b}}, {"base_color", {0, 0, 0}}}; };
    return {{"models",
             {{{"shape", "box"},
               {"rotation", {0, 0, 17}},
               {"scale", {1.4, 0.7, 0.1}},
               {"position", {-0.3, 0.2, 0}},
               {"material", emissive(1, 1, 1)}},
              {{"shape", "sphere"}, {"scale", 0.8}, {"position", {0.6, -0.3, -0.3}}, {"material", emissive(0.2, 0.9, 0.4)}},
              {{"shape", "box"},
               {"rotation", {0, 0, -61}},
               {"scale", {0.02, 1.8, 0.02}},
               {"position", {0.1, 0, -0.5}},
               {"material", emissive(1, 0.5, 0.2)}}}},
            {"environment", {{"color", {0.02, 0.03, 0.05}}, {"ibl", false}}},
            {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
            {"render", {{"ambient", 0.0}}}};
}

Json withRender(Json doc, const Json& render) {
    for (auto& [k, v] : render.items()) doc["render"][k] = v;
    return doc;
}

// Renders `frames` frames of `scene` with exactly the effects in `effects` on (the tone mapper
// off: clamp and encode) and returns the last.
Image renderFrames(Scene& scene, const std::string& effects, int frames, const std::function<void(post::ChainSettings&)>& tweak = {},
                   const std::function<void(int)>& beforeFrame = {}) {
    return test::renderEffects(scene, kW, kH, effects, frames, tweak, beforeFrame);
}

Image renderDocFrames(const Json& doc, const std::string& effects, int frames,
                      const std::function<void(post::ChainSettings&)>& tweak = {}) {
    Scene scene = parseScene(doc, "");
    return renderFrames(scene, effects, frames, tweak);
}

double meanError(const Image& a, const Image& b, const std::vector<bool>& mask = {}) { return test::meanRgbError(a, b, mask); }

}  // namespace

TEST(TaaJitter, HaltonTwoThreeIsTheRadicalInverse) {
    EXPECT_FLOAT_EQ(post::halton(1, 2), 0.5f);
    EXPECT_FLOAT_EQ(post::halton(2, 2), 0.25f);
    EXPECT_FLOAT_EQ(post::halton(3, 2), 0.75f);
    EXPECT_FLOAT_EQ(post::halton(1, 3), 1.0f / 3.0f);
    EXPECT_FLOAT_EQ(post::halton(5, 3), 2.0f / 3.0f + 1.0f / 9.0f);
    // Sixteen points cover the pixel: each quarter of each axis holds four of them.
    int quarters[2][4] = {};
    for (uint32_t i = 0; i < 16; ++i) {
        glm::vec2 j = post::taaJitter(i, 16);
        ASSERT_GE(j.x, -0.5f);
        ASSERT_LT(j.x, 0.5f);
        ++quarters[0][int((j.x + 0.5f) * 4)];
        ++quarters[1][int((j.y + 0.5f) * 4)];
    }
    for (int q = 0; q < 4; ++q) EXPECT_EQ(quarters[0][q], 4);
    for (int q = 0; q < 4; ++q) EXPECT_GE(quarters[1][q], 3);
    EXPECT_EQ(post::taaJitter(3, 16), post::taaJitter(19, 16)) << "the sequence repeats";
}

TEST_F(Taa, AStillSceneAfter32FramesIsCloserToSupersamplingThanMsaa4x) {
    Json doc = edgeScene();
    Image ref = renderDocFrames(withRender(doc, {{"aa", "ssaa"}, {"ssaa_factor", 4}}), "none", 1);
    Image none = renderDocFrames(doc, "none", 1);
    Image msaa = renderDocFrames(withRender(doc, {{"aa", "msaa"}, {"msaa_samples", 4}}), "none", 1);
    Image first = renderDocFrames(doc, "taa", 1);
    Image taa = renderDocFrames(doc, "taa", 32);
    Image clamp =
        renderDocFrames(doc, "taa", 32, [](post::ChainSettings& s) { s.get<post::TaaSettings>().variant = post::TaaNeighbourhood::clamp; });
    double eNone = meanError(none, ref), eMsaa = meanError(msaa, ref), eFirst = meanError(first, ref), eTaa = meanError(taa, ref),
           eClamp = meanError(clamp, ref);
    RecordProperty("error_none", std::to_string(eNone));
    RecordProperty("error_msaa4", std::to_string(eMsaa));
    RecordProperty("error_taa_first_frame", std::to_string(eFirst));
    RecordProperty("error_taa32_variance_clip", std::to_string(eTaa));
    RecordProperty("error_taa32_clamp", std::to_string(eClamp));
    EXPECT_LT(eTaa, eMsaa) << "taa " << eTaa << " msaa4 " << eMsaa << " none " << eNone;
    EXPECT_LT(eClamp, eMsaa) << "taa clamp " << eClamp << " msaa4 " << eMsaa;
    EXPECT_GT(eFirst, 2.0 * eTaa) << "the first frame has nothing to accumulate: " << eFirst << " vs " << eTaa;
}

namespace {

// A grey bar 4 pixels wide, 1 unit in front of a checkerboard (texels about 4 pixels wide),
// moving left on screen 3 pixels a frame. The pixels it uncovers more than a pixel behind it
// reproject to where it was the frame before (the motion of the 3×3 neighbourhood's nearest
// sample is the background's): their history is the bar's grey, inside the checkerboard's
// neighbourhood box, so only the depth test drops it.
struct MovingBar {
    std::filesystem::path dir;
    static constexpr float kStep = 3.0f / 33.0f;  // world units a frame (33 pixels per unit at the bar)
    static constexpr int kFrames = 16;

    MovingBar() : dir(std::filesystem::temp_directory_path() / "afterglow_taa_test") {
        std::filesystem::create_directories(dir);
        Image checker;
        checker.width = checker.height = 16;
        checker.u8.resize(16 * 16 * 4);
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                uint8_t v = (x + y) % 2 ? 255 : 0;
                uint8_t* p = &checker.u8[size_t(y * 16 + x) * 4];
                p[0] = p[1] = p[2] = v;
                p[3] = 255;
            }
        writePng(dir / "checker.png", checker);
    }
    ~MovingBar() { std::filesystem::remove_all(dir); }

    // With `background` false the bar alone, white: its coverage of each pixel.
    Scene scene(bool background, const std::string& aa) const {
        Json bar = {{"shape", "box"},
                    {"scale", {0.12, 3.0, 0.06}},
                    {"position", {-0.7, 0, -1}},
                    {"material", {{"base_color", {0, 0, 0}}, {"emissive", background ? Json{0.3, 0.3, 0.3} : Json{1, 1, 1}}}}};
        Json plane = {{"shape", "plane"},
                      {"rotation", {-90, 0, 0}},
                      {"scale", 2.9},
                      {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1, 1, 1}}, {"emissive_texture", "checker.png"}}}};
        Json models = background ? Json{plane, bar} : Json{bar};
        Json doc = {{"models", models},
                    {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                    {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
                    {"render", {{"ambient", 0.0}, {"aa", aa}, {"ssaa_factor", 4}}}};
        return parseScene(doc, dir / "bar.json");
    }
    static glm::mat4 barAt(int frame) {
        return glm::translate(glm::mat4(1.0f), glm::vec3(-0.7f + kStep * float(frame), 0.0f, -1.0f)) *
               glm::scale(glm::mat4(1.0f), glm::vec3(0.12f, 3.0f, 0.06f));
    }
    // The bar's coverage of each pixel at `frame` (0..1, from the frame supersampled 4×4).
    std::vector<float> coverage(int frame) const {
        Scene s = scene(false, "ssaa");
        s.instances[0].transform = barAt(frame);
        Image img = renderFrames(s, "none", 1);
        std::vector<float> c(size_t(kW) * kH);
        for (size_t px = 0; px < c.size(); ++px) c[px] = float(img.u8[px * 4]) / 255.0f;
        return c;
    }
    // Pixels the bar covered fully in one of the last six frames and is now clear of by a pixel.
    std::vector<bool> uncovered() const {
        std::vector<float> now = coverage(kFrames - 1);
        std::vector<bool> mask(now.size(), false);
        std::vector<std::vector<float>> before;
        for (int f = kFrames - 7; f < kFrames - 1; ++f) before.push_back(coverage(f));
        for (int y = 1; y + 1 < int(kH); ++y)
            for (int x = 1; x + 1 < int(kW); ++x) {
                bool clear = true;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) clear = clear && now[size_t((y + dy) * int(kW) + x + dx)] == 0.0f;
                bool was = false;
                for (auto& b : before) was = was || b[size_t(y * int(kW) + x)] > 0.99f;
                mask[size_t(y * int(kW) + x)] = clear && was;
            }
        return mask;
    }
    // The last of kFrames frames with TAA: its neighbourhood bound, depth rejection on or off.
    Image taa(post::TaaNeighbourhood bound, bool depthRejection) const {
        Scene s = scene(true, "none");
        return renderFrames(
            s, "taa", kFrames,
            [&](post::ChainSettings& c) {
                c.get<post::TaaSettings>().variant = bound;
                c.get<post::TaaSettings>().depthRejection = depthRejection;
            },
            [&](int f) { s.instances[1].transform = barAt(f); });
    }
    Image reference() const {
        Scene s = scene(true, "ssaa");
        s.instances[1].transform = barAt(kFrames - 1);
        return renderFrames(s, "none", 1);
    }
};

}  // namespace

TEST_F(Taa, AMovingBarLeavesNoTrailWhereDepthRejectsTheHistory) {
    MovingBar bar;
    std::vector<bool> mask = bar.uncovered();
    size_t pixels = size_t(std::count(mask.begin(), mask.end(), true));
    ASSERT_GT(pixels, 300u) << "the bar uncovers a band of pixels";
    Image ref = bar.reference();
    using N = post::TaaNeighbourhood;
    Image defaults = bar.taa(N::variance_clip, true), depthOnly = bar.taa(N::none, true), neither = bar.taa(N::none, false);
    double eDefaults = meanError(defaults, ref, mask), eDepth = meanError(depthOnly, ref, mask), eNeither = meanError(neither, ref, mask);
    RecordProperty("uncovered_pixels", std::to_string(pixels));
    RecordProperty("error_defaults", std::to_string(eDefaults));
    RecordProperty("error_depth_rejection_alone", std::to_string(eDepth));
    RecordProperty("error_no_rejection", std::to_string(eNeither));
    EXPECT_LT(eDefaults, 12.0) << "uncovered pixels match the reference (mean |error| of 255)";
    EXPECT_LT(eDepth, 12.0) << "the depth test alone drops the bar's history";
    EXPECT_GT(eNeither, 2.0 * eDepth) << "without any rejection the bar's grey stays behind it: " << eNeither;
}

TEST_F(Taa, UpscalingFromHalfSizeConvergesNearTheFullSizeImage) {
    Json doc = edgeScene();
    Image ref = renderDocFrames(withRender(doc, {{"aa", "ssaa"}, {"ssaa_factor", 4}}), "none", 1);
    Image full = renderDocFrames(doc, "taa", 32);
    Image half = renderDocFrames(withRender(doc, {{"resolution_scale", 0.5}}), "taa", 64);
    Image nearest = renderDocFrames(withRender(doc, {{"resolution_scale", 0.5}}), "taa", 1);
    double eFull = meanError(full, ref), eHalf = meanError(half, ref), eNearest = meanError(nearest, ref), apart = meanError(half, full);
    RecordProperty("error_full", std::to_string(eFull));
    RecordProperty("error_half_64_frames", std::to_string(eHalf));
    RecordProperty("error_half_first_frame", std::to_string(eNearest));
    RecordProperty("half_vs_full", std::to_string(apart));
    EXPECT_LT(apart, 4.0) << "half-size TAA after 64 frames vs full-size after 32 (mean |difference| of 255)";
    EXPECT_LT(eHalf, 0.5 * eNearest) << "accumulation, not the first frame's nearest samples";
}

TEST_F(Taa, EveryAntiAliasingCombinationRendersCleanly) {
    Json doc = edgeScene();
    for (Json render : {Json{{"aa", "none"}}, Json{{"aa", "msaa"}, {"msaa_samples", 4}}, Json{{"aa", "ssaa"}, {"ssaa_factor", 2}}})
        for (const char* method : {"none", "fxaa", "smaa", "taa"})
            for (double scale : {1.0, 0.75}) {
                if (scale < 1.0 && std::string(method) != "taa") continue;
                Json d = withRender(doc, render);
                d["render"]["resolution_scale"] = scale;
                d["post"] = {{"aa", method}, {"taa", {{"sharpen", true}}}};
                Scene scene = parseScene(d, "");
                render::Renderer r(test::context(), test::compiler(), scene);
                render::FrameRequest req;
                req.width = 48;
                req.height = 27;
                req.readHdr = true;
                for (int i = 0; i < 2; ++i) {
                    render::FrameResult f = r.render(req);
                    ASSERT_EQ(f.ldr.width, 48) << render.dump() << " " << method << " " << scale;
                    ASSERT_EQ(f.hdr.height, 27);
                }
            }
}

TEST_F(Taa, BadSettingsAreOneLineErrors) {
    Json doc = edgeScene();
    doc["render"]["resolution_scale"] = 0.3;
    EXPECT_EQ(test::errorOf([&] { parseScene(doc, "s.json"); }), "s.json: render.resolution_scale: 0.3 is out of range [0.5, 1]");
    doc["render"]["resolution_scale"] = 0.5;
    doc["post"] = {{"aa", "mlaa"}};
    EXPECT_EQ(test::errorOf([&] { post::readChainSettings(doc["post"], "s.json"); }),
              "s.json: post.aa: expected one of none, taa, fxaa, smaa");
    doc["post"] = {{"aa", "fxaa"}};
    Scene scene = parseScene(doc, "s.json");
    render::Renderer r(test::context(), test::compiler(), scene);
    EXPECT_EQ(test::errorOf([&] { r.render({}); }),
              "render.resolution_scale: 0.5 needs an effect that reconstructs the output size: enable post.taa (or set 1)");
}
