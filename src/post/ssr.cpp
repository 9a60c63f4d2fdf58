#include "post/ssr.h"

#include "post/pyramid.h"
#include "post/ssr_composite_push.hlsli"
#include "post/ssr_push.hlsli"

namespace afterglow::post {

namespace {

// The thesis's composite: lerp toward the reflection by reflectivity × strength.
graph::ResourceId addMirrorComposite(PostContext& pc, graph::ResourceId hdr, graph::ResourceId mask, const SsrSettings& s) {
    using CompositePush = shader::SsrCompositePush;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    const SsrSettings* sp = &s;
    const gpu::Pipeline& comp =
        pc.pipelines.compute({"post/ssr_composite.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(CompositePush));
    return addFullscreenPass(pc, "ssr.composite", comp, {hdr, mask, pc.frame.material}, "ssr.hdr", w, h, VK_FORMAT_R16G16B16A16_SFLOAT,
                             pushWhenRecorded([sp, w, h] {
                                 return CompositePush{{w, h}, sp->strength};
                             }));
}

// A pass of ssr.hlsl (`pipe`: its trace or its composite entry). Each reads the image,
// depth, normal, material and environment at bindings 0-5 and 7 and writes its first output at
// 6; `extra` images sit at their bindings, and further outputs at theirs.
struct SsrOutput {
    uint32_t binding;
    std::string name;
    VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
    graph::ViewAs viewAs = graph::ViewAs::Auto;
};
struct SsrPassIo {
    std::vector<std::pair<uint32_t, graph::ResourceId>> extra;
    std::vector<SsrOutput> outputs;
};

std::vector<graph::ResourceId> addSsrPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe, graph::ResourceId hdr,
                                          const SsrPassIo& io, const std::function<shader::SsrPush()>& makePush) {
    const FrameInputs& f = pc.frame;
    const uint32_t w = f.width, h = f.height;
    gpu::Context* ctx = &pc.ctx;
    VkSampler linear = pc.samplers.linearClamp.handle(), envSampler = pc.samplers.linearWrapU.handle();
    VkImageView env = f.envMap;
    graph::ResourceId depth = f.depth, normal = f.normal, material = f.material;
    std::vector<graph::ResourceId> outs;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : {hdr, depth, normal, material}) b.read(r);
                     for (auto& [binding, r] : io.extra) b.read(r);
                     for (const SsrOutput& o : io.outputs) {
                         outs.push_back(b.create(o.name, w, h, o.format, graph::Usage::StorageWrite));
                         b.viewAs(outs.back(), o.viewAs);
                     }
                 })
        .execute([=, &pipe, extra = io.extra, outputs = io.outputs](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            d.sampled(0, p.image(hdr).view())
                .sampled(1, p.image(depth).view())
                .sampled(2, p.image(normal).view())
                .sampled(3, p.image(material).view())
                .sampled(4, env)
                .sampler(5, linear)
                .sampler(7, envSampler);
            for (auto& [binding, r] : extra) d.sampled(binding, p.image(r).view());
            for (size_t i = 0; i < outputs.size(); ++i) d.storage(outputs[i].binding, p.image(outs[i]).view());
            d.push(*ctx, p.cmd, pipe);
            shader::SsrPush push = makePush();
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return outs;
}

const char* variantDefine(SsrVariant v) { return v == SsrVariant::linear ? "0" : v == SsrVariant::dda ? "1" : "2"; }

using shader::SsrPush;

// The push constants of every ssr.hlsl pass, read from the live settings when it is recorded.
std::function<SsrPush()> ssrPush(const PostContext& pc, const SsrSettings& s, float depthLevels, float colorLevels) {
    const FrameInputs* fp = &pc.frame;
    const SsrSettings* sp = &s;
    return [fp, sp, depthLevels, colorLevels]() {
        const FrameInputs& f = *fp;
        const SsrSettings& s = *sp;
        SsrPush push{};
        push.proj = {f.proj[0][0], f.proj[1][1], f.proj[2][2], f.proj[3][2]};
        glm::mat3 r(f.invView);  // columns; the shader wants rows
        push.invView0 = {r[0][0], r[1][0], r[2][0], colorLevels};
        push.invView1 = {r[0][1], r[1][1], r[2][1], kGlossyConeSlope};
        push.invView2 = {r[0][2], r[1][2], r[2][2], depthLevels};
        push.env = {f.envIntensity, f.envRotation, f.envMips, f.envHasMap ? 1.0f : 0.0f};
        push.envColor = glm::vec4(f.envColor, s.strength);  // w: the brdf composite's strength
        push.size[0] = f.width;
        push.size[1] = f.height;
        push.maxSteps = uint32_t(s.maxSteps);
        push.stride = s.variant == SsrVariant::linear ? s.stride * kLinearStrideUnit : s.stride;
        push.thickness = s.thickness;
        push.maxDistance = s.maxDistance;
        // dda: the start offset's scale; stochastic: the ray pattern's rotation, turned every
        // frame (by the golden ratio) while an effect accumulates frames, else held still.
        const bool stochastic = stochasticGlossy(s, f.accumulates);
        push.jitter = !stochastic ? s.dda.jitter : f.accumulates ? float(f.params.index % 4096u) * 0.6180340f : 0.0f;
        push.refine = uint32_t(s.dda.refine);
        return push;
    };
}

// The trace's outputs: ssr.reflection (rgb reflection, a confidence) and with statistics ssr.hits.
// `stochastic`: one ray per pixel from the GGX lobe, then the resolve of the rays around each pixel.
struct Traced {
    graph::ResourceId reflection = -1, hits = -1;
};
Traced addTrace(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s, SsrPassIo trace, const std::function<SsrPush()>& makePush,
                const std::vector<std::pair<std::string, std::string>>& defines) {
    const bool stochastic = stochasticGlossy(s, pc.frame.accumulates);
    const char* entry = stochastic ? "traceStochastic" : "main";
    if (stochastic) {
        trace.outputs.push_back({6, "ssr.rays", VK_FORMAT_R32G32B32A32_SFLOAT});  // what each ray reflects, its density
        trace.outputs.push_back({13, "ssr.ray_hits", VK_FORMAT_R32G32B32A32_SFLOAT});
    } else {
        trace.outputs.push_back({6, "ssr.reflection", VK_FORMAT_R16G16B16A16_SFLOAT, graph::ViewAs::Alpha});  // debug view: where it hit
    }
    if (s.statistics) trace.outputs.push_back({12, "ssr.hits"});
    const gpu::Pipeline& pipe = pc.pipelines.compute({"post/ssr.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, defines}, sizeof(SsrPush));
    std::vector<graph::ResourceId> traced = addSsrPass(pc, "ssr.trace", pipe, hdr, trace, makePush);
    Traced out{traced[0], s.statistics ? traced.back() : -1};
    if (stochastic) {
        const gpu::Pipeline& resolve =
            pc.pipelines.compute({"post/ssr.hlsl", "resolveStochastic", VK_SHADER_STAGE_COMPUTE_BIT, defines}, sizeof(SsrPush));
        SsrPassIo io{{{8, traced[0]}, {14, traced[1]}}, {{6, "ssr.reflection", VK_FORMAT_R16G16B16A16_SFLOAT, graph::ViewAs::Alpha}}};
        for (auto& [binding, r] : trace.extra)
            if (binding == 18) io.extra.push_back({binding, r});  // the planar reflection, which it takes on its plane
        out.reflection = addSsrPass(pc, "ssr.resolve", resolve, hdr, io, makePush)[0];
    }
    return out;
}

}  // namespace

bool stochasticGlossy(const SsrSettings& s, bool accumulates) {
    return s.glossy && (s.glossyMethod == SsrGlossy::stochastic || (s.glossyMethod == SsrGlossy::automatic && accumulates));
}

int raysAveraged(const SsrSettings& s, bool accumulates) { return s.resolveRays * (accumulates ? kAccumulatedFrames : 1); }

SsrOutputs addSsr(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s) {
    const FrameInputs& f = pc.frame;
    SsrOutputs out;
    const bool traces = f.reflection < 0;  // else a given reflection (the study's ray-traced one) stands in for the trace
    // The variant, glossy, statistics and the pyramids' levels shape the graph; the numbers are
    // read from the live settings when the passes are recorded.
    SsrPassIo trace;
    // hiz marches the depth pyramid, glossy reads the colour pyramid: built together.
    Pyramids pyramids;
    if (traces && (s.variant == SsrVariant::hiz || s.glossy))
        pyramids = addPyramids(pc, s.variant == SsrVariant::hiz ? uint32_t(s.hiz.levels) : 0, hdr,
                               s.glossy ? colorPyramidLevels(f.width, f.height, kColorPyramidLevels) : 0, "ssr.pyramids");
    auto makePush = ssrPush(pc, s, float(pyramids.depth.levels), float(pyramids.color.levels));
    if (traces) {
        // The hit's environment reflection re-aimed at the ray needs lighting's specular weight.
        const bool viewCorrection = f.specular >= 0;
        if (viewCorrection) trace.extra.push_back({9, f.specular});
        // Each object's own depth, where the renderer gives its back faces, in place of thickness.
        const bool backDepth = s.backFaces && f.backDepth >= 0;
        if (backDepth) trace.extra.push_back({10, f.backDepth});
        if (pyramids.depth.image >= 0) trace.extra.push_back({11, pyramids.depth.image});
        if (pyramids.color.image >= 0) trace.extra.push_back({17, pyramids.color.image});
        // The planar reflection, where the renderer draws one, in place of the trace on its plane.
        const bool planar = f.planarReflection >= 0;
        if (planar) trace.extra.push_back({18, f.planarReflection});
        std::vector<std::pair<std::string, std::string>> defines = {{"VARIANT", variantDefine(s.variant)},
                                                                    {"GLOSSY", s.glossy ? "1" : "0"},
                                                                    {"STOCHASTIC", stochasticGlossy(s, f.accumulates) ? "1" : "0"},
                                                                    {"RESOLVE_RADIUS", std::to_string(s.resolveRadius)},
                                                                    {"RESOLVE_RAYS", std::to_string(s.resolveRays)},
                                                                    {"RAYS_AVERAGED", std::to_string(raysAveraged(s, f.accumulates))},
                                                                    {"STATISTICS", s.statistics ? "1" : "0"},
                                                                    {"VIEW_CORRECTION", viewCorrection ? "1" : "0"},
                                                                    {"BACK_DEPTH", backDepth ? "1" : "0"},
                                                                    {"PLANAR", planar ? "1" : "0"}};
        Traced traced = addTrace(pc, hdr, s, trace, makePush, defines);
        out.mask = traced.reflection;
        out.hits = traced.hits;
    } else {
        out.mask = f.reflection;
    }
    if (f.specular >= 0 && s.composite == SsrComposite::brdf) {
        // The reflection in place of the environment's specular light (ssr.hlsl's composite entry).
        const gpu::Pipeline& comp = pc.pipelines.compute({"post/ssr.hlsl", "composite", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(SsrPush));
        out.hdr = addSsrPass(pc, "ssr.composite", comp, hdr, {{{8, out.mask}, {9, f.specular}}, {{6, "ssr.hdr"}}}, makePush)[0];
    } else {
        out.hdr = addMirrorComposite(pc, hdr, out.mask, s);
    }
    return out;
}

static graph::ResourceId addSsrImage(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s) { return addSsr(pc, hdr, s).hdr; }

Effect ssrEffect() {
    return makeEffect<SsrSettings>("ssr", Stage::Hdr,
                                   "screen-space reflections in place of the environment's specular light (or the thesis's mirror blend)",
                                   "variant", addSsrImage);
}

}  // namespace afterglow::post
