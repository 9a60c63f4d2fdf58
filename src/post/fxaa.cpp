#include "post/fxaa.h"

#include "post/fxaa_push.hlsli"

namespace afterglow::post {

graph::ResourceId addFxaa(PostContext& pc, graph::ResourceId ldr, const FxaaSettings& s) {
    using Push = shader::FxaaPush;
    const gpu::Pipeline& pipe = pc.pipelines.compute({"post/fxaa.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    // Built when the pass is recorded: a moved slider applies without rebuilding the graph.
    const FxaaSettings* sp = &s;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    return addFullscreenPass(pc, "fxaa", pipe, {ldr}, "fxaa.ldr", w, h, VK_FORMAT_R8G8B8A8_UNORM, pushWhenRecorded([sp, w, h] {
                                 return Push{{w, h}, sp->edgeThreshold, sp->edgeThresholdMin, sp->subpixel, uint32_t(sp->searchSteps)};
                             }));
}

Effect fxaaEffect() {
    Effect e =
        makeEffect<FxaaSettings>("fxaa", Stage::Display, "fast approximate anti-aliasing (Lottes 2009) on display values", "", addFxaa);
    e.antiAliasing = true;
    return e;
}

}  // namespace afterglow::post
