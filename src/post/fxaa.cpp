#include "post/fxaa.h"

namespace afterglow::post {

graph::ResourceId addFxaa(PostContext& pc, graph::ResourceId ldr, const FxaaSettings& s) {
    const gpu::Pipeline& pipe = pc.pipelines.compute({"post/fxaa.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, fullscreenBindings(1));
    struct {
        uint32_t size[2];
        float edgeThreshold, edgeThresholdMin, subpixel;
        uint32_t steps;
    } push{{pc.frame.width, pc.frame.height}, s.edgeThreshold, s.edgeThresholdMin, s.subpixel, uint32_t(s.searchSteps)};
    return addFullscreenPass(pc, "fxaa", pipe, {ldr}, "fxaa.ldr", pc.frame.width, pc.frame.height, VK_FORMAT_R8G8B8A8_UNORM,
                             pushOf(push));
}

Effect fxaaEffect() {
    return makeEffect<FxaaSettings>("fxaa", Stage::Display, "fast approximate anti-aliasing (Lottes 2009) on display values", "", addFxaa);
}

}  // namespace afterglow::post
