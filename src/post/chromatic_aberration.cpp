#include "post/chromatic_aberration.h"

#include "post/chromatic_aberration_push.hlsli"

namespace afterglow::post {

graph::ResourceId addChromaticAberration(PostContext& pc, graph::ResourceId hdr, const ChromaticAberrationSettings& s) {
    using Push = shader::ChromaticAberrationPush;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    const gpu::Pipeline& pipe =
        pc.pipelines.compute({"post/chromatic_aberration.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    const ChromaticAberrationSettings* sp = &s;
    return addFullscreenPass(pc, "chromatic_aberration", pipe, {hdr}, "chromatic_aberration.hdr", w, h, VK_FORMAT_R16G16B16A16_SFLOAT,
                             pushWhenRecorded([sp, w, h] {
                                 return Push{{w, h}, sp->amount, uint32_t(sp->samples)};
                             }));
}

Effect chromaticAberrationEffect() {
    return makeEffect<ChromaticAberrationSettings>("chromatic_aberration", Stage::Hdr,
                                                   "lateral chromatic aberration: colours separating toward the edges", "",
                                                   addChromaticAberration);
}

}  // namespace afterglow::post
