#include "post/bloom.h"

#include <fmt/format.h>

#include <cmath>

#include "post/bloom_push.hlsli"

namespace afterglow::post {

namespace {

using shader::BloomPush;

constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

}  // namespace

BloomSettings matchedGaussian(const BloomSettings& pyramid) {
    // The pyramid's halo grows with 2^levels. kPyramidSigma is the Gaussian sigma (pixels) with
    // the same RMS halo radius per 2^(levels-1) at radius 1, measured with
    // Bloom.VariantsAtMatchedSettingsHaveMatchingWidth (96×96, 2×2 spot) on lavapipe.
    constexpr double kPyramidSigma = 1.39;
    double sigma = kPyramidSigma * std::exp2(pyramid.pyramid.levels - 1) * pyramid.radius;
    // One H+V pass of the thesis's 9-tap kernel at tap spacing r has sigma 1.689 r; n passes
    // sqrt(n) times that. Keep r <= 2 texels so the taps don't skip pixels.
    constexpr double kPassSigma = 1.689;
    BloomSettings g = pyramid;
    g.variant = BloomVariant::gaussian;
    g.gaussian.iterations = std::max(1, int(std::ceil(std::pow(sigma / (kPassSigma * 2.0), 2.0))));
    g.radius = float(sigma / (kPassSigma * std::sqrt(double(g.gaussian.iterations))));
    return g;
}

graph::ResourceId addBloom(PostContext& pc, graph::ResourceId hdr, const BloomSettings& s) {
    auto pipe = [&](const char* entry) -> const gpu::Pipeline& {
        return pc.pipelines.compute({"post/bloom.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(BloomPush));
    };
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    // The variant, the levels and the iterations shape the graph; the numbers are read from the
    // live settings when each pass is recorded, so moving them never rebuilds it. `fill` sets the
    // pass's own fields from them.
    using Fill = void (*)(BloomPush&, const BloomSettings&);
    const BloomSettings* sp = &s;
    // Every entry of bloom.hlsl reads two images and the dirt (only the composite uses it).
    const graph::ResourceId dirt = importLensDirt(pc, s.dirt, "bloom.dirt");
    auto pass = [&](const std::string& name, const char* entry, graph::ResourceId a, graph::ResourceId b, uint32_t ow, uint32_t oh,
                    BloomPush fixed, Fill fill) {
        const graph::ResourceDecl& in = pc.graph.resource(a);
        fixed.outSize[0] = ow;
        fixed.outSize[1] = oh;
        fixed.texelA[0] = 1.0f / float(in.width);
        fixed.texelA[1] = 1.0f / float(in.height);
        return addFullscreenPass(pc, "bloom." + name, pipe(entry), {a, b, dirt}, "bloom." + name, ow, oh, kFormat,
                                 pushWhenRecorded([sp, fixed, fill] {
                                     BloomPush p = fixed;
                                     p.threshold = sp->threshold;
                                     p.knee = sp->pyramid.knee;
                                     p.intensity = sp->intensity;
                                     p.dirt = sp->dirt.intensity;
                                     if (fill) fill(p, *sp);
                                     return p;
                                 }));
    };

    if (s.variant == BloomVariant::gaussian) {
        graph::ResourceId cur = pass("bright", "brightPass", hdr, hdr, w, h, {}, nullptr);
        for (int i = 0; i < s.gaussian.iterations; ++i) {
            graph::ResourceId hz = pass(fmt::format("blur{}h", i), "blur", cur, cur, w, h, {},
                                        [](BloomPush& p, const BloomSettings& b) { p.direction[0] = b.radius; });
            cur = pass(fmt::format("blur{}v", i), "blur", hz, hz, w, h, {},
                       [](BloomPush& p, const BloomSettings& b) { p.direction[1] = b.radius; });
        }
        BloomPush comp{};
        comp.mode = 0;
        return pass("composite", "composite", hdr, cur, w, h, comp, nullptr);
    }

    // pyramid
    std::vector<graph::ResourceId> down;
    graph::ResourceId cur = hdr;
    uint32_t lw = w, lh = h;
    for (int i = 0; i < s.pyramid.levels; ++i) {
        lw = std::max(1u, lw / 2);
        lh = std::max(1u, lh / 2);
        BloomPush p{};
        p.firstLevel = i == 0;
        cur = pass(fmt::format("down{}", i), "downsample", cur, cur, lw, lh, p, nullptr);
        down.push_back(cur);
        if (lw == 1 && lh == 1) break;
    }
    graph::ResourceId up = down.back();
    for (int i = int(down.size()) - 2; i >= 0; --i) {
        const graph::ResourceDecl& d = pc.graph.resource(down[size_t(i)]);
        up = pass(fmt::format("up{}", i), "upsample", up, down[size_t(i)], d.width, d.height, {},
                  [](BloomPush& p, const BloomSettings& b) { p.scale = b.radius; });
    }
    BloomPush comp{};
    comp.mode = 1;
    comp.scale = 1.0f / float(down.size());
    return pass("composite", "composite", hdr, up, w, h, comp, nullptr);
}

Effect bloomEffect() {
    Effect e = makeEffect<BloomSettings>("bloom", Stage::Hdr, "light bleeding around bright areas", "variant", addBloom);
    // The two methods compared at the same halo width: gaussian is made from the pyramid.
    e.comparison.note = "matched radius";
    e.selectVariant = [](EffectSettings& s, const std::string& v) {
        BloomSettings& b = settingsAs<BloomSettings>(s);
        BloomVariant variant;
        if (!parseChoice(v, variant)) throw Error("bloom", "no variant '" + v + "'");
        b.variant = BloomVariant::pyramid;
        if (variant == BloomVariant::gaussian) b = matchedGaussian(b);
    };
    return e;
}

}  // namespace afterglow::post
