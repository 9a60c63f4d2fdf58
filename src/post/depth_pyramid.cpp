#include "post/depth_pyramid.h"

#include <algorithm>

#include "post/depth_pyramid_push.hlsli"

namespace afterglow::post {

namespace {

using Push = shader::DepthPyramidPush;

const gpu::Pipeline& pyramidPipeline(PostContext& pc, const char* entry) {
    return pc.pipelines.compute({"post/depth_pyramid.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
}

// Each level reads the one before it, written by the previous dispatch of the same pass.
void betweenLevels(VkCommandBuffer cmd) {
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

void dispatchLevel(gpu::Context& ctx, VkCommandBuffer cmd, const gpu::Pipeline& pipe, gpu::Descriptors& d, glm::uvec2 dst, glm::uvec2 src) {
    gpu::bindPipeline(cmd, pipe);
    d.push(ctx, cmd, pipe);
    Push push{dst, src};
    gpu::pushConstants(cmd, pipe, push);
    gpu::dispatch2D(cmd, dst.x, dst.y);
}

glm::uvec2 levelSize(uint32_t w, uint32_t h, uint32_t level) { return {std::max(1u, w >> level), std::max(1u, h >> level)}; }

}  // namespace

uint32_t paddedPyramidSize(uint32_t n, uint32_t levels) {
    const uint32_t cell = 1u << (levels - 1);
    return (n + cell - 1) / cell * cell;
}

DepthPyramid addDepthPyramid(PostContext& pc, uint32_t levels, const std::string& name) {
    levels = std::clamp(levels, 1u, kMaxDepthPyramidLevels);
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    DepthPyramid out{-1, levels, paddedPyramidSize(w, levels), paddedPyramidSize(h, levels)};
    const gpu::Pipeline& first = pyramidPipeline(pc, "depthLevel0");
    const gpu::Pipeline& down = pyramidPipeline(pc, "depthDown");
    gpu::Context* ctx = &pc.ctx;
    graph::ResourceId depth = pc.frame.depth, image = -1;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(depth);
                     image = b.create(name, out.width, out.height, VK_FORMAT_R32_SFLOAT, graph::Usage::StorageWrite, levels);
                 })
        .execute([=, &first, &down](graph::PassContext& p) {
            const gpu::Image& pyr = p.image(image);
            gpu::Descriptors d0;
            d0.sampled(0, p.image(depth).view()).storage(2, pyr.mipView(0));
            dispatchLevel(*ctx, p.cmd, first, d0, {out.width, out.height}, {w, h});
            for (uint32_t m = 1; m < levels; ++m) {
                betweenLevels(p.cmd);
                gpu::Descriptors d;
                d.sampled(1, pyr.mipView(m - 1), VK_IMAGE_LAYOUT_GENERAL).storage(2, pyr.mipView(m));
                dispatchLevel(*ctx, p.cmd, down, d, levelSize(out.width, out.height, m), levelSize(out.width, out.height, m - 1));
            }
        });
    out.image = image;
    return out;
}

}  // namespace afterglow::post
