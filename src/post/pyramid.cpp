#include "post/pyramid.h"

#include <algorithm>

#include "post/pyramid_push.hlsli"

namespace afterglow::post {

namespace {

using shader::PyramidPush;

// Levels one dispatch writes of each pyramid: four, the last three from groupshared memory (its
// 8×8 threads' texels reduced to 4×4, 2×2, 1).
constexpr uint32_t kLevelsPerDispatch = 4;

glm::uvec2 levelSize(glm::uvec2 size, uint32_t level) { return {std::max(1u, size.x >> level), std::max(1u, size.y >> level)}; }

// The levels of a pyramid of `levels` that the dispatch starting at `first` writes.
uint32_t levelsFrom(uint32_t levels, uint32_t first) { return first < levels ? std::min(levels - first, kLevelsPerDispatch) : 0; }

const gpu::Pipeline& reducePipeline(PostContext& pc, uint32_t depthLevels, uint32_t colorLevels, bool first) {
    return pc.pipelines.compute(
        {"post/pyramid.hlsl",
         "reduce",
         VK_SHADER_STAGE_COMPUTE_BIT,
         {{"DEPTH_LEVELS", std::to_string(depthLevels)}, {"COLOR_LEVELS", std::to_string(colorLevels)}, {"FIRST", first ? "1" : "0"}}},
        sizeof(PyramidPush));
}

// What one dispatch binds of a pyramid at `base` (pyramid.hlsl: source, the level before, four
// levels written): the source or the level before its first, and the levels it writes.
void bindLevels(gpu::Descriptors& d, uint32_t base, VkImageView source, const gpu::Image& pyr, uint32_t first, uint32_t count) {
    if (count == 0) return;
    if (first == 0) d.sampled(base, source);
    else d.sampled(base + 1, pyr.mipView(first - 1), VK_IMAGE_LAYOUT_GENERAL);
    for (uint32_t j = 0; j < count; ++j) d.storage(base + 2 + j, pyr.mipView(first + j));
}

}  // namespace

uint32_t paddedPyramidSize(uint32_t n, uint32_t levels) {
    const uint32_t cell = 1u << (levels - 1);
    return (n + cell - 1) / cell * cell;
}

uint32_t colorPyramidLevels(uint32_t w, uint32_t h, uint32_t most) {
    uint32_t levels = 1;
    while (levels < most && std::max(w, h) >> levels > 0) ++levels;
    return levels;
}

Pyramids addPyramids(PostContext& pc, uint32_t depthLevels, graph::ResourceId colorSource, uint32_t colorLevels, const std::string& name) {
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    Pyramids out;
    if (depthLevels > 0) {
        depthLevels = std::min(depthLevels, kMaxDepthPyramidLevels);
        out.depth = {-1, depthLevels, paddedPyramidSize(w, depthLevels), paddedPyramidSize(h, depthLevels)};
    }
    if (colorSource < 0) colorLevels = 0;
    out.color.levels = colorLevels;
    const glm::uvec2 depthSize{out.depth.width, out.depth.height}, colorSize{w, h};
    // The dispatches, their pipelines chosen now (the graph is built before any pass records):
    // per four levels one for each pyramid, the two kinds apart as one module cannot hold both
    // (gpu/shader.cpp turns every storage image's format to unknown, and two float images of
    // unknown format are one type declared twice, which SPIR-V forbids). The depth and colour
    // dispatches of the same levels do not wait for each other.
    struct Dispatch {
        const gpu::Pipeline* pipe;
        uint32_t first, depthLevels, colorLevels;
    };
    std::vector<Dispatch> dispatches;
    for (uint32_t first = 0; first < std::max(depthLevels, colorLevels); first += kLevelsPerDispatch) {
        if (uint32_t n = levelsFrom(depthLevels, first)) dispatches.push_back({&reducePipeline(pc, n, 0, first == 0), first, n, 0});
        if (uint32_t n = levelsFrom(colorLevels, first)) dispatches.push_back({&reducePipeline(pc, 0, n, first == 0), first, 0, n});
    }
    const graph::ResourceId depthSource = pc.frame.depth;
    gpu::Context* ctx = &pc.ctx;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     if (depthLevels > 0) {
                         b.read(depthSource);
                         out.depth.image = b.create(name + ".depth", depthSize.x, depthSize.y, VK_FORMAT_R32_SFLOAT,
                                                    graph::Usage::StorageWrite, depthLevels);
                     }
                     if (colorLevels > 0) {
                         b.read(colorSource);
                         out.color.image =
                             b.create(name + ".color", w, h, VK_FORMAT_R16G16B16A16_SFLOAT, graph::Usage::StorageWrite, colorLevels);
                     }
                 })
        .execute([=, depth = out.depth.image, color = out.color.image](graph::PassContext& p) {
            for (size_t k = 0; k < dispatches.size(); ++k) {
                const auto [pipe, first, dn, cn] = dispatches[k];
                if (first > 0 && dispatches[k - 1].first != first)  // the levels before, written
                    gpu::memoryBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
                gpu::Descriptors d;
                if (dn > 0) bindLevels(d, 0, p.image(depthSource).view(), p.image(depth), first, dn);
                if (cn > 0) bindLevels(d, 6, p.image(colorSource).view(), p.image(color), first, cn);
                gpu::bindPipeline(p.cmd, *pipe);
                d.push(*ctx, p.cmd, *pipe);
                PyramidPush push{depthSize, {w, h}, colorSize, first, 0};
                gpu::pushConstants(p.cmd, *pipe, push);
                glm::uvec2 grid = dn > 0 ? levelSize(depthSize, first) : levelSize(colorSize, first);
                gpu::dispatch2D(p.cmd, grid.x, grid.y);
            }
        });
    return out;
}

}  // namespace afterglow::post
