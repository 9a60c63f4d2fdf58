#include "post/dof.h"

#include <algorithm>
#include <cmath>

#include "post/dof_push.hlsli"

namespace afterglow::post {

float CircleOfConfusion::radius(float viewDepth) const {
    float inverse = std::isinf(viewDepth) ? 0.0f : 1.0f / viewDepth;
    return std::clamp(scale * (1.0f / focusDistance - inverse), -maxRadius, maxRadius);
}

CircleOfConfusion circleOfConfusion(const FrameInputs& f, const DofSettings& s) {
    const CameraLens& lens = f.lens;
    float diameter = s.aperture > 0.0f ? lens.focalLength / s.aperture : lens.apertureDiameter;
    CircleOfConfusion c;
    c.scale = diameter * float(f.height) * std::abs(f.proj[1][1]) / 4.0f;
    c.focusDistance = s.focusDistance > 0.0f ? s.focusDistance : lens.focusDistance;
    c.maxRadius = s.maxRadius * float(f.height);
    return c;
}

namespace {

using shader::DofPush;
constexpr VkFormat kLayerFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

glm::uvec2 tileGrid(const FrameInputs& f) { return {(f.width + DOF_TILE - 1) / DOF_TILE, (f.height + DOF_TILE - 1) / DOF_TILE}; }

// Every pass's push constants, from this frame and the live settings (read when recorded).
DofPush dofPush(const FrameInputs& f, const DofSettings& s, glm::uvec2 outSize) {
    CircleOfConfusion c = circleOfConfusion(f, s);
    DofPush p{};
    p.proj = {f.proj[0][0], f.proj[1][1], f.proj[2][2], f.proj[3][2]};
    p.lens = {c.scale, c.focusDistance, c.maxRadius, s.blades >= 3 ? float(s.blades) : 0.0f};
    p.focusPoint = {s.focusX, s.focusY};
    p.bladeRotation = glm::radians(s.bladeRotation);
    const bool half = s.variant == DofVariant::gather && s.halfResolution;
    p.flags = (s.autofocus ? DOF_AUTOFOCUS : 0u) | (half ? DOF_HALF_RESOLUTION : 0u);
    p.resolution = half ? 0.5f : 1.0f;
    p.size = {f.width, f.height};
    p.outSize = outSize;
    p.tiles = tileGrid(f);
    p.rings = uint32_t(s.rings);
    p.dilation = int(std::ceil(c.maxRadius / float(DOF_TILE)));
    return p;
}

struct Output {
    std::string name;
    glm::uvec2 size;
    VkFormat format = kLayerFormat;
};

// A pass of `file` (entry `entry`): `inputs` sampled at 0..n-1, the linear-clamp sampler at n,
// `outputs` as storage images from n+1; dispatched over the first output.
std::vector<graph::ResourceId> addDofPass(PostContext& pc, const DofSettings& s, const std::string& name, const std::string& file,
                                          const std::string& entry, std::vector<std::pair<std::string, std::string>> defines,
                                          const std::vector<graph::ResourceId>& inputs, const std::vector<Output>& outputs) {
    const gpu::Pipeline& pipe = pc.pipelines.compute({file, entry, VK_SHADER_STAGE_COMPUTE_BIT, std::move(defines)}, sizeof(DofPush));
    std::vector<graph::ResourceId> outs;
    gpu::Context* ctx = &pc.ctx;
    VkSampler sampler = pc.samplers.linearClamp.handle();
    const FrameInputs* fp = &pc.frame;
    const DofSettings* sp = &s;
    const glm::uvec2 size = outputs.front().size;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : inputs) b.read(r);
                     for (const Output& o : outputs)
                         outs.push_back(b.create(o.name, o.size.x, o.size.y, o.format, graph::Usage::StorageWrite));
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            uint32_t n = uint32_t(inputs.size());
            for (uint32_t i = 0; i < n; ++i) d.sampled(i, p.image(inputs[i]).view());
            d.sampler(n, sampler);
            for (uint32_t i = 0; i < outs.size(); ++i) d.storage(n + 1 + i, p.image(outs[i]).view());
            d.push(*ctx, p.cmd, pipe);
            DofPush push = dofPush(*fp, *sp, size);
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, size.x, size.y);
        });
    return outs;
}

struct LayerPair {
    graph::ResourceId far = -1, near = -1;
};

LayerPair gaussianLayers(PostContext& pc, graph::ResourceId hdr, graph::ResourceId coc, const DofSettings& s) {
    const glm::uvec2 full{pc.frame.width, pc.frame.height};
    auto h = addDofPass(pc, s, "dof.blur_h", "post/dof_blur.hlsl", "main", {{"AXIS", "0"}}, {hdr, hdr, coc},
                        {{"dof.far_h", full}, {"dof.near_h", full}});
    auto v = addDofPass(pc, s, "dof.blur_v", "post/dof_blur.hlsl", "main", {{"AXIS", "1"}}, {h[0], h[1], coc},
                        {{"dof.far", full}, {"dof.near", full}});
    return {v[0], v[1]};
}

LayerPair gatherLayers(PostContext& pc, graph::ResourceId hdr, graph::ResourceId coc, const DofSettings& s) {
    const glm::uvec2 layer = s.halfResolution ? glm::uvec2{std::max(1u, (pc.frame.width + 1) / 2), std::max(1u, (pc.frame.height + 1) / 2)}
                                              : glm::uvec2{pc.frame.width, pc.frame.height};
    const glm::uvec2 tiles = tileGrid(pc.frame);
    graph::ResourceId pre =
        addDofPass(pc, s, "dof.prefilter", "post/dof_prefilter.hlsl", "main", {}, {hdr, coc}, {{"dof.prefiltered", layer}})[0];
    graph::ResourceId t =
        addDofPass(pc, s, "dof.tiles", "post/dof_tiles.hlsl", "tiles", {}, {coc}, {{"dof.tiles", tiles, VK_FORMAT_R16G16_SFLOAT}})[0];
    t = addDofPass(pc, s, "dof.dilate", "post/dof_tiles.hlsl", "dilate", {}, {t}, {{"dof.reach", tiles, VK_FORMAT_R16G16_SFLOAT}})[0];
    auto g = addDofPass(pc, s, "dof.gather", "post/dof_gather.hlsl", "main", {}, {pre, t},
                        {{"dof.far_gathered", layer}, {"dof.near_gathered", layer}});
    auto f = addDofPass(pc, s, "dof.fill", "post/dof_fill.hlsl", "main", {}, {g[0], g[1], t}, {{"dof.far", layer}, {"dof.near", layer}});
    return {f[0], f[1]};
}

}  // namespace

graph::ResourceId addDof(PostContext& pc, graph::ResourceId hdr, const DofSettings& s) {
    const glm::uvec2 full{pc.frame.width, pc.frame.height};
    graph::ResourceId coc =
        addDofPass(pc, s, "dof.coc", "post/dof_coc.hlsl", "main", {}, {pc.frame.depth}, {{"dof.coc", full, VK_FORMAT_R16_SFLOAT}})[0];
    LayerPair layers = s.variant == DofVariant::gaussian ? gaussianLayers(pc, hdr, coc, s) : gatherLayers(pc, hdr, coc, s);
    return addDofPass(pc, s, "dof.composite", "post/dof_composite.hlsl", "main", {}, {hdr, coc, layers.far, layers.near},
                      {{"dof.hdr", full}})[0];
}

Effect dofEffect() {
    Effect e = makeEffect<DofSettings>(
        "dof", Stage::Hdr, "depth of field of the camera's lens (thin lens): near and far layers, gaussian or gather (Jimenez 2014)",
        "variant", addDof);
    return e;
}

}  // namespace afterglow::post
