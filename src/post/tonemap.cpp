#include "post/tonemap.h"

#include <algorithm>
#include <cmath>

namespace afterglow::post {

graph::ResourceId addTonemap(PostContext& pc, graph::ResourceId hdr, const TonemapSettings& s) {
    int op = int(std::find(TonemapSettings::kOperators.begin(), TonemapSettings::kOperators.end(), s.op) -
                 TonemapSettings::kOperators.begin());
    const gpu::Pipeline& pipe = pc.pipelines.compute(
        {"post/tonemap.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {{"OPERATOR", std::to_string(op)}}},
        {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE});
    uint32_t w = pc.frame.width, h = pc.frame.height;
    graph::ResourceId out = -1;
    struct {
        uint32_t size[2];
        float exposure, k, white, gamma;
        uint32_t srgb;
    } push{{w, h}, std::exp2(s.exposure), s.k, s.white, s.gamma, s.encoding == "srgb" ? 1u : 0u};
    gpu::Context* ctx = &pc.ctx;
    pc.graph.addPass(
        "tonemap", graph::PassKind::Compute,
        [&](graph::PassBuilder& b) {
            b.read(hdr);
            out = b.create("ldr", w, h, VK_FORMAT_R8G8B8A8_UNORM, graph::Usage::StorageWrite);
        }).execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors().sampled(0, p.image(hdr).view()).storage(1, p.image(out).view()).push(*ctx, p.cmd, pipe);
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

}  // namespace afterglow::post
