#include "post/ssr.h"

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

// A pass of ssr.hlsl (`pipe`: its trace or its composite entry). Both read the image, depth,
// normal, material and environment at bindings 0-5 and 7 and write one image at 6; `extra`
// images follow from binding 8.
graph::ResourceId addSsrPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe, graph::ResourceId hdr,
                             const std::vector<graph::ResourceId>& extra, const std::string& output, graph::ViewAs viewAs,
                             const std::function<shader::SsrPush()>& makePush) {
    const FrameInputs& f = pc.frame;
    const uint32_t w = f.width, h = f.height;
    gpu::Context* ctx = &pc.ctx;
    VkSampler linear = pc.samplers.linearClamp.handle(), envSampler = pc.samplers.linearWrapU.handle();
    VkImageView env = f.envMap;
    graph::ResourceId depth = f.depth, normal = f.normal, material = f.material, out = -1;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : {hdr, depth, normal, material}) b.read(r);
                     for (graph::ResourceId r : extra) b.read(r);
                     out = b.create(output, w, h, VK_FORMAT_R16G16B16A16_SFLOAT, graph::Usage::StorageWrite);
                     b.viewAs(out, viewAs);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            d.sampled(0, p.image(hdr).view())
                .sampled(1, p.image(depth).view())
                .sampled(2, p.image(normal).view())
                .sampled(3, p.image(material).view())
                .sampled(4, env)
                .sampler(5, linear)
                .storage(6, p.image(out).view())
                .sampler(7, envSampler);
            for (size_t i = 0; i < extra.size(); ++i) d.sampled(uint32_t(8 + i), p.image(extra[i]).view());
            d.push(*ctx, p.cmd, pipe);
            shader::SsrPush push = makePush();
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

}  // namespace

SsrOutputs addSsr(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s) {
    const FrameInputs& f = pc.frame;
    const uint32_t w = f.width, h = f.height;
    using Push = shader::SsrPush;
    const gpu::Pipeline& trace = pc.pipelines.compute(
        {"post/ssr.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {{"VARIANT", s.variant == SsrVariant::linear ? "0" : "1"}}}, sizeof(Push));
    // Matrices change every frame and numeric settings whenever they are moved: the push
    // constants are built when the pass is recorded, from the frame's values and the live settings.
    const FrameInputs* fp = &pc.frame;
    const SsrSettings* sp = &s;
    auto makePush = [fp, sp, w, h]() {
        const FrameInputs& f = *fp;
        const SsrSettings& s = *sp;
        Push push{};
        push.proj = {f.proj[0][0], f.proj[1][1], f.proj[2][2], f.proj[3][2]};
        glm::mat3 r(f.invView);  // columns; the shader wants rows
        push.invView0 = {r[0][0], r[1][0], r[2][0], 0};
        push.invView1 = {r[0][1], r[1][1], r[2][1], 0};
        push.invView2 = {r[0][2], r[1][2], r[2][2], 0};
        push.env = {f.envIntensity, f.envRotation, f.envMips, f.envHasMap ? 1.0f : 0.0f};
        push.envColor = glm::vec4(f.envColor, s.strength);  // w: the brdf composite's strength
        push.size[0] = w;
        push.size[1] = h;
        push.maxSteps = uint32_t(s.maxSteps);
        push.stride = s.variant == SsrVariant::linear ? s.stride * kLinearStrideUnit : s.stride;
        push.thickness = s.thickness;
        push.maxDistance = s.maxDistance;
        push.jitter = s.dda.jitter;
        push.refine = uint32_t(s.dda.refine);
        return push;
    };

    SsrOutputs out;
    // The debug view of the reflection shows where the trace hit (its alpha).
    graph::ResourceId mask = addSsrPass(pc, "ssr.trace", trace, hdr, {}, "ssr.reflection", graph::ViewAs::Alpha, makePush);
    out.mask = mask;
    if (f.specular >= 0 && s.composite == SsrComposite::brdf) {
        // The reflection in place of the environment's specular light (ssr.hlsl's composite entry).
        const gpu::Pipeline& comp = pc.pipelines.compute({"post/ssr.hlsl", "composite", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
        out.hdr = addSsrPass(pc, "ssr.composite", comp, hdr, {mask, f.specular}, "ssr.hdr", graph::ViewAs::Auto, makePush);
    } else {
        out.hdr = addMirrorComposite(pc, hdr, mask, s);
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
