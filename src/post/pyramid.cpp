#include "post/pyramid.h"

#include <algorithm>

#include "post/pyramid_push.hlsli"

namespace afterglow::post {

namespace {

using Push = shader::PyramidPush;

const gpu::Pipeline& pyramidPipeline(PostContext& pc, const char* entry) {
    return pc.pipelines.compute({"post/pyramid.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
}

glm::uvec2 levelSize(glm::uvec2 size, uint32_t level) { return {std::max(1u, size.x >> level), std::max(1u, size.y >> level)}; }

// The entries and bindings of one kind of pyramid in pyramid.hlsl: `first` reads the source at
// binding `base`, `down` the level before at base + 1; both write base + 2.
struct PyramidKind {
    const char* first;
    const char* down;
    uint32_t base;
    VkFormat format;
};
constexpr PyramidKind kDepth{"depthLevel0", "depthDown", 0, VK_FORMAT_R32_SFLOAT};
constexpr PyramidKind kColor{"colorLevel0", "colorDown", 3, VK_FORMAT_R16G16B16A16_SFLOAT};

// One pass named `name` writing image `name` (`levels` mips of `size`, level 0 from `source` of
// `sourceSize`). Each level reads the one before it, written by the previous dispatch of the pass.
graph::ResourceId addPyramid(PostContext& pc, const std::string& name, const PyramidKind& kind, graph::ResourceId source,
                             glm::uvec2 sourceSize, glm::uvec2 size, uint32_t levels) {
    const uint32_t base = kind.base;
    const VkFormat format = kind.format;
    const char *first = kind.first, *down = kind.down;
    const gpu::Pipeline &firstPipe = pyramidPipeline(pc, first), &downPipe = pyramidPipeline(pc, down);
    gpu::Context* ctx = &pc.ctx;
    graph::ResourceId image = -1;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(source);
                     image = b.create(name, size.x, size.y, format, graph::Usage::StorageWrite, levels);
                 })
        .execute([=, &firstPipe, &downPipe](graph::PassContext& p) {
            const gpu::Image& pyr = p.image(image);
            for (uint32_t m = 0; m < levels; ++m) {
                gpu::Descriptors d;
                if (m == 0) {
                    d.sampled(base, p.image(source).view());
                } else {
                    gpu::memoryBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
                    d.sampled(base + 1, pyr.mipView(m - 1), VK_IMAGE_LAYOUT_GENERAL);
                }
                d.storage(base + 2, pyr.mipView(m));
                const gpu::Pipeline& pipe = m == 0 ? firstPipe : downPipe;
                gpu::bindPipeline(p.cmd, pipe);
                d.push(*ctx, p.cmd, pipe);
                Push push{levelSize(size, m), m == 0 ? sourceSize : levelSize(size, m - 1)};
                gpu::pushConstants(p.cmd, pipe, push);
                gpu::dispatch2D(p.cmd, push.dstSize.x, push.dstSize.y);
            }
        });
    return image;
}

}  // namespace

uint32_t paddedPyramidSize(uint32_t n, uint32_t levels) {
    const uint32_t cell = 1u << (levels - 1);
    return (n + cell - 1) / cell * cell;
}

DepthPyramid addDepthPyramid(PostContext& pc, uint32_t levels, const std::string& name) {
    levels = std::clamp(levels, 1u, kMaxDepthPyramidLevels);
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    DepthPyramid out{-1, levels, paddedPyramidSize(w, levels), paddedPyramidSize(h, levels)};
    out.image = addPyramid(pc, name, kDepth, pc.frame.depth, {w, h}, {out.width, out.height}, levels);
    return out;
}

uint32_t colorPyramidLevels(uint32_t w, uint32_t h, uint32_t most) {
    uint32_t levels = 1;
    while (levels < most && std::max(w, h) >> levels > 0) ++levels;
    return levels;
}

graph::ResourceId addColorPyramid(PostContext& pc, graph::ResourceId image, uint32_t levels, const std::string& name) {
    const glm::uvec2 size{pc.frame.width, pc.frame.height};
    return addPyramid(pc, name, kColor, image, size, size, levels);
}

}  // namespace afterglow::post
