#include "post/bloom.h"

#include <fmt/format.h>

#include <cmath>

namespace afterglow::post {

namespace {

struct Push {
    uint32_t outSize[2];
    float texelA[2];
    float direction[2];
    float threshold, knee, intensity, scale;
    uint32_t firstLevel, mode;
};

constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

}  // namespace

BloomSettings matchedGaussian(const BloomSettings& pyramid) {
    // The pyramid's halo grows with 2^levels. kPyramidSigma is the Gaussian sigma (pixels) with
    // the same RMS halo radius per 2^(levels-1) at radius 1, measured with
    // Bloom.VariantsAtMatchedSettingsHaveMatchingWidth (96×96, 2×2 spot) on lavapipe.
    constexpr double kPyramidSigma = 1.39;
    double sigma = kPyramidSigma * std::exp2(pyramid.levels - 1) * pyramid.radius;
    // One H+V pass of the seed's 9-tap kernel at tap spacing r has sigma 1.689 r; n passes
    // sqrt(n) times that. Keep r <= 2 texels so the taps don't skip pixels.
    constexpr double kPassSigma = 1.689;
    BloomSettings g = pyramid;
    g.variant = "gaussian";
    g.iterations = std::max(1, int(std::ceil(std::pow(sigma / (kPassSigma * 2.0), 2.0))));
    g.radius = float(sigma / (kPassSigma * std::sqrt(double(g.iterations))));
    return g;
}

graph::ResourceId addBloom(PostContext& pc, graph::ResourceId hdr, const BloomSettings& s) {
    auto pipe = [&](const char* entry) -> const gpu::Pipeline& {
        return pc.pipelines.compute({"post/bloom.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, fullscreenBindings(2));
    };
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    auto pass = [&](const std::string& name, const char* entry, graph::ResourceId a, graph::ResourceId b, uint32_t ow, uint32_t oh,
                    Push p) {
        p.outSize[0] = ow;
        p.outSize[1] = oh;
        const graph::ResourceDecl& in = pc.graph.resource(a);
        p.texelA[0] = 1.0f / float(in.width);
        p.texelA[1] = 1.0f / float(in.height);
        return addFullscreenPass(pc, "bloom." + name, pipe(entry), {a, b}, "bloom." + name, ow, oh, kFormat, pushOf(p));
    };
    Push base{};
    base.threshold = s.threshold;
    base.knee = s.knee;
    base.intensity = s.intensity;

    if (s.variant == "gaussian") {
        graph::ResourceId bright = pass("bright", "brightPass", hdr, hdr, w, h, base);
        graph::ResourceId cur = bright;
        for (int i = 0; i < s.iterations; ++i) {
            Push ph = base, pv = base;
            ph.direction[0] = s.radius;
            pv.direction[1] = s.radius;
            graph::ResourceId hz = pass(fmt::format("blur{}h", i), "blur", cur, cur, w, h, ph);
            cur = pass(fmt::format("blur{}v", i), "blur", hz, hz, w, h, pv);
        }
        Push pcomp = base;
        pcomp.mode = 0;
        return pass("composite", "composite", hdr, cur, w, h, pcomp);
    }

    // pyramid
    std::vector<graph::ResourceId> down;
    graph::ResourceId cur = hdr;
    uint32_t lw = w, lh = h;
    for (int i = 0; i < s.levels; ++i) {
        lw = std::max(1u, lw / 2);
        lh = std::max(1u, lh / 2);
        Push p = base;
        p.firstLevel = i == 0;
        cur = pass(fmt::format("down{}", i), "downsample", cur, cur, lw, lh, p);
        down.push_back(cur);
        if (lw == 1 && lh == 1) break;
    }
    graph::ResourceId up = down.back();
    for (int i = int(down.size()) - 2; i >= 0; --i) {
        const graph::ResourceDecl& d = pc.graph.resource(down[size_t(i)]);
        Push p = base;
        p.scale = s.radius;
        up = pass(fmt::format("up{}", i), "upsample", up, down[size_t(i)], d.width, d.height, p);
    }
    Push pcomp = base;
    pcomp.mode = 1;
    pcomp.scale = 1.0f / float(down.size());
    return pass("composite", "composite", hdr, up, w, h, pcomp);
}

Effect bloomEffect() {
    Effect e = makeEffect<BloomSettings>("bloom", Stage::Hdr, "light bleeding around bright areas", "variant", addBloom);
    // The two methods compared at the same halo width: gaussian is made from the pyramid.
    e.comparison.note = "matched radius";
    e.selectVariant = [](EffectSettings& s, const std::string& v) {
        BloomSettings& b = settingsAs<BloomSettings>(s);
        b.variant = "pyramid";
        if (v == "gaussian") b = matchedGaussian(b);
        else if (v != "pyramid") throw Error("bloom", "no variant '" + v + "'");
    };
    return e;
}

}  // namespace afterglow::post
