// Tone mapping: each operator's values at known inputs against the published formulas (written
// here independently of the shader), monotonic, black stays black; auto exposure converges.
#include "post/tonemap.h"

#include <cmath>

#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

float srgbEncode(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

glm::vec3 mul(const float m[3][3], glm::vec3 v) {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// Reference curves, from the publications named in shaders/post/tonemap.hlsl.
glm::vec3 reference(const std::string& op, glm::vec3 c) {
    if (op == "clamp") return glm::clamp(c, 0.0f, 1.0f);
    if (op == "exponential") return 1.0f - glm::exp(-0.6f * c);
    if (op == "reinhard") return c / (1.0f + c);
    if (op == "reinhard_extended") return c * (1.0f + c / 16.0f) / (1.0f + c);  // white = 4
    if (op == "aces_fitted") {
        const float in[3][3] = {{0.59719f, 0.35458f, 0.04823f}, {0.07600f, 0.90834f, 0.01566f}, {0.02840f, 0.13383f, 0.83777f}};
        const float out[3][3] = {{1.60475f, -0.53108f, -0.07367f}, {-0.10208f, 1.10813f, -0.00605f}, {-0.00327f, -0.07276f, 1.07602f}};
        glm::vec3 v = mul(in, c);
        glm::vec3 a = v * (v + 0.0245786f) - 0.000090537f, b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
        return glm::clamp(mul(out, a / b), 0.0f, 1.0f);
    }
    if (op == "hable") {
        auto f = [](glm::vec3 x) {
            const float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
            return ((x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F)) - E / F;
        };
        return f(2.0f * c) / f(glm::vec3(11.2f));
    }
    if (op == "pbr_neutral") {
        const float start = 0.76f, desat = 0.15f;
        float x = std::min({c.r, c.g, c.b});
        float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
        c -= offset;
        float peak = std::max({c.r, c.g, c.b});
        if (peak < start) return c;
        float d = 1.0f - start, np = 1.0f - d * d / (peak + d - start);
        c *= np / peak;
        float g = 1.0f - 1.0f / (desat * (peak - np) + 1.0f);
        return glm::mix(c, glm::vec3(np), g);
    }
    // agx
    const float inset[3][3] = {{0.842479062253094f, 0.0784335999999992f, 0.0792237451477643f},
                               {0.0423282422610123f, 0.878468636469772f, 0.0791661274605434f},
                               {0.0423756549057051f, 0.0784336f, 0.879142973793104f}};
    const float outset[3][3] = {{1.19687900512017f, -0.0980208811401368f, -0.0990297440797205f},
                                {-0.0528968517574562f, 1.15190312990417f, -0.0989611768448433f},
                                {-0.0529716355144438f, -0.0980434501171241f, 1.15107367264116f}};
    glm::vec3 x = mul(inset, c);
    for (int i = 0; i < 3; ++i) {
        float e = std::clamp(std::log2(std::max(x[i], 1e-10f)), -12.47393f, 4.026069f);
        float t = (e + 12.47393f) / (4.026069f + 12.47393f);
        float t2 = t * t, t4 = t2 * t2;
        x[i] = 15.5f * t4 * t2 - 40.14f * t4 * t + 31.96f * t4 - 6.868f * t2 * t + 0.4298f * t2 + 0.1191f * t - 0.00232f;
    }
    x = mul(outset, x);
    return glm::pow(glm::clamp(x, 0.0f, 1.0f), glm::vec3(2.2f));
}

const std::vector<glm::vec3> kInputs = {{0, 0, 0}, {0.01f, 0.01f, 0.01f}, {0.18f, 0.18f, 0.18f}, {0.5f, 0.5f, 0.5f}, {1, 1, 1}, {2, 2, 2},
                                        {4, 4, 4}, {16, 16, 16},          {1.0f, 0.2f, 0.05f},   {0.05f, 0.3f, 2.0f}};

std::vector<float> tonemapPixels(const std::vector<glm::vec3>& in, post::TonemapSettings s, int frames = 1) {
    std::vector<float> hdr;
    for (glm::vec3 c : in) hdr.insert(hdr.end(), {c.r, c.g, c.b, 1.0f});
    return runEffect(
        hdr, uint32_t(in.size()), 1, [&](post::PostContext& pc, graph::ResourceId r) { return post::addTonemap(pc, r, s); }, frames);
}

}  // namespace

class Tonemap : public GpuTest {};

TEST_F(Tonemap, OperatorsMatchPublishedFormulas) {
    for (const std::string op : post::kTonemapOperatorNames) {
        post::TonemapSettings s;
        parseChoice(op, s.op);
        std::vector<float> out = tonemapPixels(kInputs, s);
        for (size_t i = 0; i < kInputs.size(); ++i) {
            glm::vec3 want = reference(op, kInputs[i]);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(out[i * 4 + size_t(c)], srgbEncode(want[c]), 1.6f / 255.0f)
                    << op << " at input " << kInputs[i][c] << " channel " << c;
        }
    }
}

TEST_F(Tonemap, MonotonicAndBlackStaysBlack) {
    std::vector<glm::vec3> ramp;
    for (int i = 0; i < 64; ++i) ramp.push_back(glm::vec3(std::exp2(-8.0f + 14.0f * float(i) / 63.0f)));
    ramp.insert(ramp.begin(), glm::vec3(0.0f));
    for (const std::string op : post::kTonemapOperatorNames) {
        post::TonemapSettings s;
        parseChoice(op, s.op);
        std::vector<float> out = tonemapPixels(ramp, s);
        EXPECT_LE(out[0], 1.0f / 255.0f) << op << ": black stays black";
        for (size_t i = 1; i < ramp.size(); ++i) EXPECT_GE(out[i * 4], out[(i - 1) * 4]) << op << " at " << ramp[i].r;
        EXPECT_GT(out[ramp.size() * 4 - 4], out[4]) << op << " maps the range to something";
    }
}

TEST_F(Tonemap, ExposureScalesBeforeTheCurveAndGammaEncodingWorks) {
    post::TonemapSettings s;
    s.op = post::TonemapOperator::clamp;
    s.exposure = 1.0f;  // ×2
    s.encoding = post::DisplayEncoding::gamma;
    s.gamma = 1.8f;  // the thesis's
    std::vector<float> out = tonemapPixels({glm::vec3(0.2f)}, s);
    EXPECT_NEAR(out[0], std::pow(0.4f, 1.0f / 1.8f), 1.0f / 255.0f);
}

// exposure_mode = camera: a sunlit surface of luminance 10000 seen at f/16, 1/125 s, ISO 100
// (EV100 = log2(16² · 125) ≈ 15) is scaled by 1 / (1.2 · 2^EV100), Lagarde & de Rousiers 2014,
// on top of the EV compensation.
TEST_F(Tonemap, CameraExposureFollowsEv100) {
    post::TonemapSettings s;
    s.op = post::TonemapOperator::clamp;
    s.exposureMode = post::ExposureMode::camera;
    s.encoding = post::DisplayEncoding::gamma;
    s.gamma = 1.0f;  // linear out
    const float ev100 = std::log2(16.0f * 16.0f * 125.0f);
    for (float ev : {0.0f, 1.0f}) {
        s.exposure = ev;
        std::vector<float> out = runEffect(
            {10000.0f, 10000.0f, 10000.0f, 1.0f}, 1, 1,
            [&](post::PostContext& pc, graph::ResourceId r) { return post::addTonemap(pc, r, s); }, 1, 0,
            [&](graph::RenderGraph&, post::FrameInputs& f) { f.lens.ev100 = ev100; });
        EXPECT_NEAR(out[0], 10000.0f * std::exp2(ev) / (1.2f * std::exp2(ev100)), 1.0f / 255.0f) << "EV " << ev;
        EXPECT_NEAR(post::cameraExposureScale(ev100), 1.0f / (1.2f * 32000.0f), 1e-9f);
    }
}

TEST_F(Tonemap, AutoExposureConvergesToTheKey) {
    // A uniform image of luminance 4: the target exposure maps it to the key 0.18.
    std::vector<glm::vec3> uniform(64, glm::vec3(4.0f));
    post::TonemapSettings s;
    s.op = post::TonemapOperator::clamp;
    s.exposureMode = post::ExposureMode::automatic;
    s.autoExposure.adaptationSpeed = 3.0f;  // per second; one frame is 1/60 s
    s.autoExposure.lowPercent = 0;
    s.autoExposure.highPercent = 0;
    float first = tonemapPixels(uniform, s, 1)[0];
    EXPECT_GT(first, 0.9f) << "starts at 0 EV: 4.0 clips";
    float after = tonemapPixels(uniform, s, 120)[0];  // 2 s: e^-6 of the gap remains
    EXPECT_NEAR(after, srgbEncode(0.18f), 0.02f);
}
