// Motion blur: facts about pixels, on CPU-made images with a synthetic velocity and depth. A still
// image, motion under half a pixel, a shutter of 0 and a first frame come out unchanged; a thin
// bright line moving sideways spreads into a streak as long as its motion while the shutter is
// open (|v|·W·shutter/dt, clamped to twice max_radius), centred on it, holding its energy; the
// reconstruction keeps a still square sharp in front of a moving background (the simple gather
// smears it), and blurs a moving square past its silhouette while the still background stays.
// Through the renderer: a moving bar blurs in its second frame, and moving the settings' numbers
// changes the blur without rebuilding the graph.
#include "post/motion_blur.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "post/chain.h"
#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

class MotionBlur : public GpuTest {};

namespace {

constexpr float kBlurNear = 0.1f;

// An HDR image with its motion (pixels per frame) and each pixel's distance (metres).
struct Input {
    uint32_t w, h;
    std::vector<float> rgba, velocity, distance;
    Input(uint32_t width, uint32_t height, float dist = 10.0f)
        : w(width),
          h(height),
          rgba(uniformImage(width, height, glm::vec3(0.0f))),
          velocity(size_t(w) * h * 2, 0.0f),
          distance(size_t(w) * h, dist) {}
    void set(uint32_t x, uint32_t y, glm::vec3 c, glm::vec2 pixelsPerFrame, float dist) {
        size_t i = size_t(y) * w + x;
        rgba[i * 4 + 0] = c.r, rgba[i * 4 + 1] = c.g, rgba[i * 4 + 2] = c.b;
        velocity[i * 2 + 0] = pixelsPerFrame.x / float(w), velocity[i * 2 + 1] = pixelsPerFrame.y / float(h);  // UV per frame
        distance[i] = dist;
    }
    void move(uint32_t x, uint32_t y, glm::vec2 pixelsPerFrame) {
        set(x, y, rgbAt(rgba, w, x, y), pixelsPerFrame, distance[size_t(y) * w + x]);
    }
};

// The camera's timing: the frame time, the shutter, and whether a previous frame exists.
struct Timing {
    float dt = 1.0f / 60.0f, shutter = 1.0f / 120.0f;
    bool hasPrevious = true;
};

gpu::Image upload(VkFormat format, uint32_t w, uint32_t h, const std::vector<float>& data) {
    gpu::ImageDesc d{format, w, h};
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image img(context(), d);
    gpu::uploadImage(context(), img, {reinterpret_cast<const uint8_t*>(data.data()), data.size() * sizeof(float)});
    return img;
}

std::vector<float> blurred(const Input& in, post::MotionBlurSettings s, const Timing& t = {}) {
    std::vector<float> depth(in.distance.size());
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = kBlurNear / in.distance[i];  // reversed Z, infinite far plane
    gpu::Image depthImage = upload(VK_FORMAT_R32_SFLOAT, in.w, in.h, depth);
    gpu::Image velocityImage = upload(VK_FORMAT_R32G32_SFLOAT, in.w, in.h, in.velocity);
    s.enabled = true;
    return runEffect(
        in.rgba, in.w, in.h, [&](post::PostContext& pc, graph::ResourceId r) { return post::addMotionBlur(pc, r, s); }, 1, 0,
        [&](graph::RenderGraph& g, post::FrameInputs& f) {
            f.depth = g.import("depth", depthImage, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
            f.velocity = g.import("velocity", velocityImage, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
            f.proj = glm::mat4(0.0f);
            f.proj[0][0] = f.proj[1][1] = 1.0f;
            f.proj[2][3] = -1.0f;
            f.proj[3][2] = kBlurNear;
            f.params.dt = t.dt;
            f.params.hasPrevious = t.hasPrevious;
            f.lens.shutter = t.shutter;
        });
}

constexpr float kMaxRadius = 0.125f;  // 8 px at 64 rows, 6 at 48: room for the streaks below
post::MotionBlurSettings variant(post::MotionBlurVariant v) {
    post::MotionBlurSettings s;
    s.variant = v;
    s.maxRadius = kMaxRadius;
    return s;
}
const post::MotionBlurVariant kVariants[] = {post::MotionBlurVariant::simple, post::MotionBlurVariant::reconstruction};

// The largest difference between `out` and the input as the GPU saw it (RGBA16F).
float largestChange(const std::vector<float>& out, const std::vector<float>& in) {
    float worst = 0.0f;
    for (size_t i = 0; i < in.size(); ++i) worst = std::max(worst, std::abs(out[i] - glm::unpackHalf1x16(glm::packHalf1x16(in[i]))));
    return worst;
}

// A still image with detail everywhere (values up to 4, HDR) and distances from 1 to 40 m.
Input stillImage(uint32_t w, uint32_t h) {
    Input in(w, h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            glm::vec3 c(float((x * 7 + y * 3) % 11) * 0.4f, float((x * x + y) % 5), float((x ^ y) % 3) * 0.7f);
            in.set(x, y, c, glm::vec2(0.0f), 1.0f + float((x * 13 + y * 5) % 40));
        }
    return in;
}

// A one-pixel bright vertical line at column kLine (R = kLineEnergy) on black; `everywhere`: the
// whole image moves by `pixelsPerFrame` (a pan), else only the line does (an object's motion).
constexpr uint32_t kLineW = 128, kLineH = 64, kLine = 60;
constexpr float kLineEnergy = 10.0f;
Input movingLine(float pixelsPerFrame, bool everywhere) {
    Input in(kLineW, kLineH);
    for (uint32_t y = 0; y < kLineH; ++y) {
        in.set(kLine, y, glm::vec3(kLineEnergy), glm::vec2(pixelsPerFrame, 0.0f), 10.0f);
        if (everywhere)
            for (uint32_t x = 0; x < kLineW; ++x) in.move(x, y, glm::vec2(pixelsPerFrame, 0.0f));
    }
    return in;
}

// The red channel of the rows, averaged: the streak's profile.
std::vector<double> meanRow(const std::vector<float>& img) {
    std::vector<double> row(kLineW, 0.0);
    for (uint32_t y = 0; y < kLineH; ++y)
        for (uint32_t x = 0; x < kLineW; ++x) row[x] += img[(size_t(y) * kLineW + x) * 4] / double(kLineH);
    return row;
}

struct Streak {
    double energy = 0, centre = 0, length = 0;  // length: of the box with the same variance, sqrt(12 σ²)
    double reach = 0;                           // the farthest pixel (centre) from the line holding 1% of the line's energy
};
Streak measure(const std::vector<double>& row) {
    Streak s;
    double m1 = 0, m2 = 0;
    for (uint32_t x = 0; x < row.size(); ++x) {
        double d = double(x) - double(kLine);
        s.energy += row[x];
        m1 += row[x] * d;
        m2 += row[x] * d * d;
        if (row[x] > 0.01 * kLineEnergy) s.reach = std::max(s.reach, std::abs(d));
    }
    s.centre = m1 / s.energy;
    s.length = std::sqrt(12.0 * std::max(m2 / s.energy - s.centre * s.centre, 0.0));
    return s;
}

}  // namespace

TEST_F(MotionBlur, AStillImageComesOutUnchanged) {
    Input still = stillImage(96, 48);
    Input slow = stillImage(96, 48);  // moves 0.8 px a frame: 0.4 px while the shutter is open
    for (uint32_t y = 0; y < slow.h; ++y)
        for (uint32_t x = 0; x < slow.w; ++x) slow.move(x, y, glm::vec2(0.6f, -0.5f));
    for (post::MotionBlurVariant v : kVariants) {
        EXPECT_EQ(largestChange(blurred(still, variant(v)), still.rgba), 0.0f) << nameOf(v);
        EXPECT_EQ(largestChange(blurred(slow, variant(v)), slow.rgba), 0.0f) << nameOf(v) << ": less than half a pixel";
    }
}

TEST_F(MotionBlur, NoShutterOrNoPreviousFrameLeavesTheImage) {
    Input pan = stillImage(96, 48);
    for (uint32_t y = 0; y < pan.h; ++y)
        for (uint32_t x = 0; x < pan.w; ++x) pan.move(x, y, glm::vec2(12.0f, 5.0f));
    for (post::MotionBlurVariant v : kVariants) {
        post::MotionBlurSettings s = variant(v);
        EXPECT_GT(largestChange(blurred(pan, s), pan.rgba), 1.0f) << nameOf(v) << ": the test's motion blurs";
        Timing closed;
        closed.shutter = 0.0f;
        EXPECT_EQ(largestChange(blurred(pan, s, closed), pan.rgba), 0.0f) << nameOf(v) << ": camera shutter 0";
        Timing first;
        first.hasPrevious = false;
        EXPECT_EQ(largestChange(blurred(pan, s, first), pan.rgba), 0.0f) << nameOf(v) << ": no previous frame";
        s.shutterScale = 0.0f;
        EXPECT_EQ(largestChange(blurred(pan, s), pan.rgba), 0.0f) << nameOf(v) << ": shutter_scale 0";
    }
}

TEST_F(MotionBlur, AMovingLineSpreadsOverItsMotionWhileTheShutterIsOpen) {
    struct Case {
        float pixelsPerFrame, shutter, dt;
    };
    // 8, 12 and 5 px of motion while open; the last moves 40 px, clamped to twice max_radius (16 px).
    const Case cases[] = {{16.0f, 1.0f / 120.0f, 1.0f / 60.0f},
                          {12.0f, 1.0f / 60.0f, 1.0f / 60.0f},
                          {20.0f, 1.0f / 240.0f, 1.0f / 60.0f},
                          {40.0f, 1.0f / 30.0f, 1.0f / 30.0f}};
    for (post::MotionBlurVariant v : kVariants)
        for (bool pan : {true, false}) {
            if (!pan && v == post::MotionBlurVariant::simple) continue;  // below: it cannot spread an object's motion
            for (const Case& c : cases) {
                double want = std::min(double(c.pixelsPerFrame) * c.shutter / c.dt, 2.0 * kMaxRadius * kLineH);
                Timing t;
                t.shutter = c.shutter;
                t.dt = c.dt;
                Streak s = measure(meanRow(blurred(movingLine(c.pixelsPerFrame, pan), variant(v), t)));
                std::string label = std::string(nameOf(v)) + (pan ? ", pan, " : ", object, ") + std::to_string(want) + " px";
                RecordProperty(label, std::to_string(s.length) + " px, energy " + std::to_string(s.energy / kLineEnergy));
                EXPECT_NEAR(s.length, want, 1.0) << label;
                EXPECT_LE(s.reach, want / 2.0 + 1.0) << label << ": no light beyond the streak";
                EXPECT_NEAR(s.centre, 0.0, 0.25) << label << ": centred on where the line is now";
                EXPECT_NEAR(s.energy / kLineEnergy, 1.0, 0.03) << label << ": the line's energy, spread";
            }
        }
}

TEST_F(MotionBlur, OnlyTheReconstructionSpreadsAnObjectsMotionPastItsSilhouette) {
    // The line alone moves: the simple gather reads the still black around it and keeps the light
    // inside the line's pixel, losing most of it; the reconstruction spreads it over 8 px.
    Input in = movingLine(16.0f, false);
    Streak simple = measure(meanRow(blurred(in, variant(post::MotionBlurVariant::simple))));
    Streak recon = measure(meanRow(blurred(in, variant(post::MotionBlurVariant::reconstruction))));
    RecordProperty("simple_energy", std::to_string(simple.energy / kLineEnergy));
    EXPECT_LT(simple.length, 0.5);
    EXPECT_LT(simple.energy / kLineEnergy, 0.2);
    EXPECT_NEAR(recon.length, 8.0, 1.0);
}

namespace {

// A 16×16 square (green, 2 m away) in the middle of vertical red/blue stripes 3 px wide (20 m
// away); `square` and `background` are their motions in pixels per frame.
constexpr uint32_t kSqW = 96, kSqH = 48, kSqX0 = 40, kSqX1 = 56, kSqY0 = 16, kSqY1 = 32;
Input squareOverStripes(glm::vec2 square, glm::vec2 background) {
    Input in(kSqW, kSqH);
    for (uint32_t y = 0; y < kSqH; ++y)
        for (uint32_t x = 0; x < kSqW; ++x) {
            bool inside = x >= kSqX0 && x < kSqX1 && y >= kSqY0 && y < kSqY1;
            glm::vec3 stripe = (x / 3) % 2 ? glm::vec3(2.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 2.0f);
            in.set(x, y, inside ? glm::vec3(0.0f, 1.0f, 0.0f) : stripe, inside ? square : background, inside ? 2.0f : 20.0f);
        }
    return in;
}
bool insideSquare(uint32_t x, uint32_t y) { return x >= kSqX0 && x < kSqX1 && y >= kSqY0 && y < kSqY1; }

// The square's green in the pixels within `reach` columns left or right of it (its rows), the
// most of any of them.
float greenBeside(const std::vector<float>& img, uint32_t reach) {
    float most = 0.0f;
    for (uint32_t y = kSqY0; y < kSqY1; ++y)
        for (uint32_t d = 1; d <= reach; ++d)
            most = std::max({most, rgbAt(img, kSqW, kSqX0 - d, y).g, rgbAt(img, kSqW, kSqX1 - 1 + d, y).g});
    return most;
}

}  // namespace

TEST_F(MotionBlur, AStillForegroundStaysSharpInFrontOfAMovingBackground) {
    // The stripes move 16 px a frame (8 px while open); the square stands still.
    Input in = squareOverStripes(glm::vec2(0.0f), glm::vec2(16.0f, 0.0f));
    std::vector<float> recon = blurred(in, variant(post::MotionBlurVariant::reconstruction));
    std::vector<float> simple = blurred(in, variant(post::MotionBlurVariant::simple));
    float squareChange = 0.0f, backgroundChange = 0.0f;
    for (uint32_t y = 0; y < kSqH; ++y)
        for (uint32_t x = 0; x < kSqW; ++x) {
            float d = glm::length(rgbAt(recon, kSqW, x, y) - rgbAt(in.rgba, kSqW, x, y));
            (insideSquare(x, y) ? squareChange : backgroundChange) = std::max(insideSquare(x, y) ? squareChange : backgroundChange, d);
        }
    RecordProperty("square_change", std::to_string(squareChange));
    RecordProperty("reconstruction_green_beside", std::to_string(greenBeside(recon, 4)));
    RecordProperty("simple_green_beside", std::to_string(greenBeside(simple, 4)));
    EXPECT_LT(squareChange, 1e-3f) << "the square, its edge pixels included";
    EXPECT_GT(backgroundChange, 0.5f) << "the stripes blur";
    EXPECT_LT(greenBeside(recon, 4), 0.01f) << "the background's blur does not carry the square's colour out";
    EXPECT_GT(greenBeside(simple, 4), 0.1f) << "the simple gather smears the still square over the background";
    // Far from the square the stripes (period 6 px) blur over 8 px toward their mean, 1.
    glm::vec3 far = rgbAt(recon, kSqW, 20, 4);
    EXPECT_NEAR(far.r + far.b, 2.0f, 0.1f);
    EXPECT_LT(std::abs(far.r - far.b), 1.0f);
}

TEST_F(MotionBlur, AMovingForegroundBlursPastItsSilhouetteOverAStillBackground) {
    // The square moves 16 px a frame (8 px while open): its light spreads 4 px past each side edge,
    // over the stripes, which stay sharp beyond that reach.
    Input in = squareOverStripes(glm::vec2(16.0f, 0.0f), glm::vec2(0.0f));
    std::vector<float> recon = blurred(in, variant(post::MotionBlurVariant::reconstruction));
    std::vector<float> simple = blurred(in, variant(post::MotionBlurVariant::simple));
    double green = 0, greenSimple = 0;
    float beyond = 0.0f;
    for (uint32_t y = kSqY0; y < kSqY1; ++y)
        for (uint32_t x = 0; x < kSqW; ++x) {
            green += rgbAt(recon, kSqW, x, y).g;
            greenSimple += rgbAt(simple, kSqW, x, y).g;
            if (x + 5 < kSqX0 || x > kSqX1 + 4)
                beyond = std::max(beyond, glm::length(rgbAt(recon, kSqW, x, y) - rgbAt(in.rgba, kSqW, x, y)));
        }
    double want = double(kSqX1 - kSqX0) * (kSqY1 - kSqY0);
    RecordProperty("reconstruction_green_energy", std::to_string(green / want));
    RecordProperty("simple_green_energy", std::to_string(greenSimple / want));
    EXPECT_GT(greenBeside(recon, 2), 0.2f) << "the square's blur covers the stripes next to it";
    EXPECT_LT(greenBeside(simple, 4), 1e-3f) << "the simple gather keeps it inside the silhouette";
    EXPECT_EQ(beyond, 0.0f) << "the still stripes beyond the blur's reach are untouched";
    EXPECT_NEAR(green / want, 1.0, 0.03) << "the square's light, spread";
}

TEST(MotionBlurSettings, RoundTripThroughJson) {
    post::ChainSettings s = post::readChainSettings(
        Json::parse(R"({"motion_blur": {"enabled": true, "variant": "simple", "samples": 9, "max_radius": 0.125, "shutter_scale": 2.5}})"),
        "scene.json");
    const post::MotionBlurSettings& m = s.get<post::MotionBlurSettings>();
    EXPECT_TRUE(m.enabled);
    EXPECT_EQ(m.variant, post::MotionBlurVariant::simple);
    EXPECT_EQ(m.samples, 9);
    EXPECT_FLOAT_EQ(m.maxRadius, 0.125f);
    EXPECT_FLOAT_EQ(m.shutterScale, 2.5f);
    EXPECT_EQ(post::writeChainSettings(s)["motion_blur"],
              Json::parse(R"({"enabled": true, "variant": "simple", "samples": 9, "max_radius": 0.125, "shutter_scale": 2.5})"));
    EXPECT_EQ(errorOf([] { post::readChainSettings(Json::parse(R"({"motion_blur": {"max_radius": 0.001}})"), "scene.json"); }),
              "scene.json: post.motion_blur.max_radius: 0.001 is out of range [0.01, 0.25]");
}

namespace {

// An emissive bar 0.6 m wide, 3 m from the camera, on a black sky (no anti-aliasing: its edges are
// sharp), at 64×32 pixels.
constexpr uint32_t kBarW = 64, kBarH = 32;
Json barScene() {
    return {
        {"models", {{{"shape", "box"}, {"scale", {0.6, 2.0, 0.1}}, {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1, 1, 1}}}}}}},
        {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
        {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
        {"render", {{"aa", "none"}, {"ambient", 0.0}}}};
}

// Frame i of the bar moving `step` metres a frame to the right.
void placeBar(Scene& scene, const glm::mat4& bar, float step, int i) {
    scene.instances[0].transform = glm::translate(glm::mat4(1.0f), glm::vec3(step * (float(i) - 0.5f), 0.0f, 0.0f)) * bar;
}

// The middle row's display values, and how many of them are neither sky nor bar.
std::vector<uint8_t> middleRow(const Image& img) {
    std::vector<uint8_t> row(kBarW);
    for (uint32_t x = 0; x < kBarW; ++x) row[x] = img.u8[(size_t(kBarH / 2) * kBarW + x) * 4];
    return row;
}
int partialPixels(const std::vector<uint8_t>& row) {
    return int(std::count_if(row.begin(), row.end(), [](uint8_t v) { return v > 5 && v < 250; }));
}

float linearOf(uint8_t v) {
    float e = float(v) / 255.0f;
    return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

TEST_F(MotionBlur, TheRendererBlursABoxMovingAcrossTheScreen) {
    // The bar moves 0.6 m (about 8.8 px) between two frames: with the default shutter (1/120 s at
    // 60 fps) each of its edges spreads over about 4.4 px in the second, and the row's light stays.
    auto render = [](const std::string& variant) {  // "" for no motion blur
        Scene scene = parseScene(barScene(), {});
        const glm::mat4 bar = scene.instances[0].transform;
        auto on = [&](post::ChainSettings& c) {
            if (variant.empty()) return;
            post::selectVariant(*post::findEffect("motion_blur"), c.at("motion_blur"), variant);
            c.get<post::MotionBlurSettings>().maxRadius = kMaxRadius;  // 4 px: the motion is not clamped
        };
        return middleRow(renderEffects(scene, kBarW, kBarH, "none", 2, on, [&](int i) { placeBar(scene, bar, 0.6f, i); }));
    };
    const std::vector<uint8_t> sharp = render("");
    EXPECT_EQ(partialPixels(sharp), 0) << "without it the bar's edges are sharp";
    for (const char* v : {"simple", "reconstruction"}) {
        const std::vector<uint8_t> blurred = render(v);
        int litOutside = 0;
        double lightSharp = 0, light = 0;
        for (uint32_t x = 0; x < kBarW; ++x) {
            litOutside += sharp[x] == 0 && blurred[x] > 5;
            lightSharp += linearOf(sharp[x]);
            light += linearOf(blurred[x]);
        }
        RecordProperty(std::string(v) + "_partial_pixels", partialPixels(blurred));
        RecordProperty(std::string(v) + "_lit_outside", litOutside);
        RecordProperty(std::string(v) + "_light", std::to_string(light / lightSharp));
        EXPECT_GE(partialPixels(blurred), 4) << v << ": both edges blurred over pixels";
        if (std::string(v) == "simple") {
            EXPECT_EQ(litOutside, 0) << "the simple gather blurs inside the bar's silhouette only";
        } else {
            EXPECT_GE(litOutside, 4) << "the bar's light spreads past its edges";
            EXPECT_NEAR(light / lightSharp, 1.0, 0.03) << "and stays";
        }
    }
}

TEST_F(MotionBlur, ItsNumbersApplyWithoutRebuildingTheGraph) {
    Scene scene = parseScene(barScene(), {});
    const glm::mat4 bar = scene.instances[0].transform;
    render::Renderer r(context(), compiler(), scene);
    post::applyEffectList(r.postSettings(), "motion_blur");
    post::MotionBlurSettings& s = r.postSettings().get<post::MotionBlurSettings>();
    s.maxRadius = kMaxRadius;
    render::FrameRequest req;
    req.width = kBarW;
    req.height = kBarH;
    int i = 0;
    auto frame = [&] {
        placeBar(scene, bar, 0.5f, i++ - 1);
        return partialPixels(middleRow(r.render(req).ldr));
    };
    EXPECT_EQ(frame(), 0) << "the first frame has no motion";
    int blurred = frame();
    s.shutterScale = 0.0f;
    EXPECT_EQ(frame(), 0) << "shutter_scale 0";
    s.shutterScale = 1.0f;
    s.maxRadius = 0.035f;  // 1.1 px: the edges blur over less
    int clamped = frame();
    RecordProperty("partial_pixels", blurred);
    RecordProperty("partial_pixels_small_radius", clamped);
    EXPECT_EQ(r.graphBuilds(), 1u) << "a numeric setting rebuilt the graph";
    EXPECT_GE(blurred, 6);
    EXPECT_GT(clamped, 0);
    EXPECT_LT(clamped, blurred);
}
