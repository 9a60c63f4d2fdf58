#include "post/lens_flare.h"

#include "post/lens_flare_push.hlsli"

namespace afterglow::post {

graph::ResourceId addLensFlare(PostContext& pc, graph::ResourceId hdr, const LensFlareSettings& s) {
    using Push = shader::LensFlarePush;
    // The light moves on screen every frame and numeric settings change without a rebuild: push
    // constants are built when the pass is recorded, from the frame's values and the live settings.
    const FrameInputs* fp = &pc.frame;
    const LensFlareSettings* sp = &s;
    auto makePush = [fp, sp](uint32_t w, uint32_t h, glm::vec2 blur) {
        const FrameInputs& f = *fp;
        const LensFlareSettings& s = *sp;
        Push push{};
        push.outSize[0] = w;
        push.outSize[1] = h;
        push.lightUv[0] = f.lightUv.x;
        push.lightUv[1] = f.lightUv.y;
        push.lightDepth = f.lightDepth;
        push.inFront = f.lightInFront ? 1.0f : 0.0f;
        push.intensity = s.intensity;
        push.step = s.step;
        // Ghost brightness follows the light's colour, normalised so intensity means the same for
        // dim and bright lights.
        float peak = std::max({f.lightColor.r, f.lightColor.g, f.lightColor.b, 1e-6f});
        push.lightColor = glm::vec4(f.lightColor / peak, 0);
        push.ghosts = uint32_t(s.ghosts);
        push.size = s.size;
        push.threshold = s.screen.threshold;
        push.distortion = s.screen.distortion;
        push.aspect = float(f.width) / float(f.height);
        push.projZ[0] = f.proj[2][2];
        push.projZ[1] = f.proj[3][2];
        push.occlusionBias = s.sprites.occlusionBias;
        push.blurX = blur.x;
        push.blurY = blur.y;
        push.dirt = s.dirt.intensity;
        return push;
    };
    const FrameInputs& f = pc.frame;
    auto pipe = [&](const char* entry) -> const gpu::Pipeline& {
        return pc.pipelines.compute({"post/lens_flare.hlsl", entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    };
    // Every entry of lens_flare.hlsl reads two images and the dirt (only the screen composite uses it).
    const graph::ResourceId dirt = importLensDirt(pc, s.dirt, "lens_flare.dirt");
    auto pass = [&](const std::string& name, const char* entry, graph::ResourceId a, graph::ResourceId b, uint32_t w, uint32_t h,
                    glm::vec2 blur = {}) {
        return addFullscreenPass(pc, "lens_flare." + name, pipe(entry), {a, b, dirt}, "lens_flare." + name, w, h,
                                 VK_FORMAT_R16G16B16A16_SFLOAT, pushWhenRecorded([makePush, w, h, blur] { return makePush(w, h, blur); }));
    };
    if (s.variant == LensFlareVariant::sprites) {
        graph::ResourceId vis = pass("visibility", "visibility", hdr, f.depth, 1, 1);
        return pass("sprites", "sprites", hdr, vis, f.width, f.height);
    }
    uint32_t w = std::max(1u, f.width / 4), h = std::max(1u, f.height / 4);
    graph::ResourceId b = pass("bright", "bright", hdr, hdr, w, h);
    graph::ResourceId feat = pass("features", "features", b, b, w, h);
    graph::ResourceId blurH = pass("blur_h", "blur", feat, feat, w, h, {1, 0});
    graph::ResourceId blurV = pass("blur_v", "blur", blurH, blurH, w, h, {0, 1});
    return pass("composite", "composite", hdr, blurV, f.width, f.height);
}

Effect lensFlareEffect() {
    return makeEffect<LensFlareSettings>("lens_flare", Stage::Hdr,
                                         "ghosts and halo of the brightest light (sprites) or of every bright pixel (screen)", "variant",
                                         addLensFlare);
}

}  // namespace afterglow::post
