#include "post/tonemap.h"

#include "post/exposure_push.hlsli"
#include "post/tonemap_push.hlsli"

#define AFTERGLOW_SAME_OPERATOR(name, NAME) static_assert(int(afterglow::post::TonemapOperator::name) == OPERATOR_##NAME);
AFTERGLOW_SAME_OPERATOR(clamp, CLAMP)
AFTERGLOW_SAME_OPERATOR(exponential, EXPONENTIAL)
AFTERGLOW_SAME_OPERATOR(reinhard, REINHARD)
AFTERGLOW_SAME_OPERATOR(reinhard_extended, REINHARD_EXTENDED)
AFTERGLOW_SAME_OPERATOR(aces_fitted, ACES_FITTED)
AFTERGLOW_SAME_OPERATOR(hable, HABLE)
AFTERGLOW_SAME_OPERATOR(agx, AGX)
AFTERGLOW_SAME_OPERATOR(pbr_neutral, PBR_NEUTRAL)
#undef AFTERGLOW_SAME_OPERATOR

#include <algorithm>
#include <cmath>

namespace afterglow::post {

namespace {

void computeBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src, VkAccessFlags2 srcAccess) {
    gpu::memoryBarrier(cmd, src, srcAccess, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                       VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

}  // namespace

// Lagarde & de Rousiers 2014, eq. 19: the luminance that saturates the sensor is
// L_max = 78 / (q·S) · N²/t, with lens attenuation q = 0.65; at S = 100 that is 1.2 · 2^EV100.
float cameraExposureScale(float ev100) { return 1.0f / (1.2f * std::exp2(ev100)); }

graph::ResourceId addTonemap(PostContext& pc, graph::ResourceId hdr, const TonemapSettings& s) {
    // Off, the tone mapper is the baseline: a plain clamp, no exposure, the display encoding.
    TonemapOperator op = s.enabled ? s.op : TonemapOperator::clamp;
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    gpu::Context* ctx = &pc.ctx;
    bool autoExposure = s.enabled && s.exposureMode == ExposureMode::automatic;
    // Auto exposure's state lives across frames (it adapts over time).
    gpu::Buffer& histogram =
        pc.state.buffer("exposure.histogram", 256 * 4,
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    gpu::Buffer& state = pc.state.buffer("exposure.state", 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkBuffer histBuf = histogram.handle(), stateBuf = state.handle();
    // Numbers are read from the live settings and the frame when the passes are recorded: moving
    // a slider never rebuilds the graph, and adaptation follows the real frame time.
    const TonemapSettings* sp = &s;
    const FrameInputs* fp = &pc.frame;

    if (autoExposure) {
        using Push = shader::ExposurePush;
        const gpu::Pipeline& build =
            pc.pipelines.compute({"post/exposure.hlsl", "buildHistogram", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
        const gpu::Pipeline& adapt = pc.pipelines.compute({"post/exposure.hlsl", "adapt", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
        pc.graph
            .addPass("tonemap.histogram", graph::PassKind::Compute,
                     [&](graph::PassBuilder& bld) {
                         bld.read(hdr);
                         bld.sideEffect();  // writes buffers the graph does not track
                     })
            .execute([=, &build, &adapt](graph::PassContext& p) {
                const TonemapSettings::Auto& t = sp->autoExposure;
                Push push{{w, h}, t.minEv, t.maxEv, t.lowPercent / 100.0f, t.highPercent / 100.0f, t.key, t.adaptationSpeed, fp->params.dt};
                vkCmdFillBuffer(p.cmd, histBuf, 0, VK_WHOLE_SIZE, 0);
                computeBarrier(p.cmd, VK_PIPELINE_STAGE_2_CLEAR_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                               VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
                gpu::bindPipeline(p.cmd, build);
                gpu::Descriptors().sampled(0, p.image(hdr).view()).buffer(1, histBuf).buffer(2, stateBuf).push(*ctx, p.cmd, build);
                gpu::pushConstants(p.cmd, build, &push, sizeof(push));
                vkCmdDispatch(p.cmd, (w + 15) / 16, (h + 15) / 16, 1);
                computeBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
                gpu::bindPipeline(p.cmd, adapt);
                gpu::Descriptors().sampled(0, p.image(hdr).view()).buffer(1, histBuf).buffer(2, stateBuf).push(*ctx, p.cmd, adapt);
                gpu::pushConstants(p.cmd, adapt, &push, sizeof(push));
                vkCmdDispatch(p.cmd, 1, 1, 1);
                computeBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
            });
    }

    using Push = shader::TonemapPush;
    const gpu::Pipeline& pipe = pc.pipelines.compute(
        {"post/tonemap.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {{"OPERATOR", std::to_string(int(op))}}}, sizeof(Push));
    graph::ResourceId out = -1;
    pc.graph
        .addPass("tonemap", graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(hdr);
                     out = b.create("ldr", w, h, VK_FORMAT_R8G8B8A8_UNORM, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            const TonemapSettings& t = *sp;
            float scale = !t.enabled ? 1.0f : std::exp2(t.exposure);
            if (t.enabled && t.exposureMode == ExposureMode::camera) scale *= cameraExposureScale(fp->lens.ev100);
            Push push{{w, h}, scale, t.k, t.white, t.gamma, t.encoding == DisplayEncoding::srgb ? 1u : 0u, autoExposure ? 1u : 0u};
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors().sampled(0, p.image(hdr).view()).storage(1, p.image(out).view()).buffer(2, stateBuf).push(*ctx, p.cmd, pipe);
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

Effect tonemapEffect() {
    Effect e = makeEffect<TonemapSettings>("tonemap", Stage::Tonemap, "exposure, tone mapping operator and display encoding", "operator",
                                           addTonemap);
    e.runsWhenOff = true;
    e.comparison.reference = VariantComparison::Reference::All;  // a family of operators, each against the chain
    e.comparison.bench = false;                                  // they differ by a few instructions in one pass
    return e;
}

}  // namespace afterglow::post
