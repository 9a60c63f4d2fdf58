#include "post/smaa.h"

#include "post/smaa_push.hlsli"
#include "post/smaa_textures.h"

namespace afterglow::post {

namespace {

constexpr VkFormat kEdgesFormat = VK_FORMAT_R8G8_UNORM;        // left, top: 0 or 1
constexpr VkFormat kWeightsFormat = VK_FORMAT_R8G8B8A8_UNORM;  // 8 bits a weight, as the reference's
constexpr VkFormat kLdrFormat = VK_FORMAT_R8G8B8A8_UNORM;

const gpu::Pipeline& pipeline(PostContext& pc, const char* file, uint32_t pushBytes,
                              std::vector<std::pair<std::string, std::string>> defines = {}) {
    return pc.pipelines.compute({file, "main", VK_SHADER_STAGE_COMPUTE_BIT, std::move(defines)}, pushBytes);
}

// A look-up table made on the CPU: uploaded once per renderer (PostState), imported into each
// graph as a read-only input.
graph::ResourceId lookupTable(PostContext& pc, const char* name, VkFormat format, uint32_t w, uint32_t h, const std::vector<uint8_t>& px) {
    gpu::ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    return pc.graph.import(name, pc.state.image(name, d, px), VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
}

graph::ResourceId addEdges(PostContext& pc, graph::ResourceId ldr, const SmaaSettings& s) {
    using Push = shader::SmaaEdgesPush;
    const char* color = s.variant == SmaaEdges::color ? "1" : "0";  // the variant shapes the graph: a define
    const gpu::Pipeline& pipe = pipeline(pc, "post/smaa_edges.hlsl", sizeof(Push), {{"COLOR_EDGES", color}});
    const SmaaSettings* sp = &s;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    return addFullscreenPass(pc, "smaa.edges", pipe, {ldr}, "smaa.edges", w, h, kEdgesFormat, pushWhenRecorded([sp, w, h] {
                                 return Push{{w, h}, sp->threshold, sp->localContrastAdaptation};
                             }));
}

graph::ResourceId addWeights(PostContext& pc, graph::ResourceId edges, const SmaaSettings& s) {
    using Push = shader::SmaaWeightsPush;
    const gpu::Pipeline& pipe = pipeline(pc, "post/smaa_weights.hlsl", sizeof(Push));
    graph::ResourceId area = lookupTable(pc, "smaa.area", VK_FORMAT_R8G8_UNORM, smaa::kAreaWidth, smaa::kAreaHeight, smaa::areaTexture());
    graph::ResourceId search =
        lookupTable(pc, "smaa.search", VK_FORMAT_R8_UNORM, smaa::kSearchWidth, smaa::kSearchHeight, smaa::searchTexture());
    const SmaaSettings* sp = &s;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    return addFullscreenPass(pc, "smaa.weights", pipe, {edges, area, search}, "smaa.weights", w, h, kWeightsFormat,
                             pushWhenRecorded([sp, w, h] {
                                 return Push{{w, h},
                                             uint32_t(sp->maxSearchSteps),
                                             uint32_t(sp->maxSearchStepsDiag),
                                             float(sp->cornerRounding) / 100.0f,
                                             sp->diagonalDetection ? shader::SMAA_DIAGONALS : 0u};
                             }));
}

}  // namespace

graph::ResourceId addSmaa(PostContext& pc, graph::ResourceId ldr, const SmaaSettings& s) {
    using Push = shader::SmaaBlendPush;
    graph::ResourceId weights = addWeights(pc, addEdges(pc, ldr, s), s);
    const gpu::Pipeline& pipe = pipeline(pc, "post/smaa_blend.hlsl", sizeof(Push));
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    return addFullscreenPass(pc, "smaa.blend", pipe, {ldr, weights}, "smaa.ldr", w, h, kLdrFormat, pushWhenRecorded([w, h] {
                                 return Push{{w, h}};
                             }));
}

Effect smaaEffect() {
    Effect e = makeEffect<SmaaSettings>("smaa", Stage::Display,
                                        "subpixel morphological anti-aliasing, SMAA 1x (Jimenez et al. 2012) on display values", "variant",
                                        addSmaa);
    e.antiAliasing = true;
    return e;
}

}  // namespace afterglow::post
