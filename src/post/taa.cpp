#include "post/taa.h"

#include <algorithm>
#include <cmath>

#include "post/taa_push.hlsli"

namespace afterglow::post {

float halton(uint32_t index, uint32_t base) {
    float f = 1.0f, r = 0.0f;
    for (uint32_t i = index; i > 0; i /= base) {
        f /= float(base);
        r += f * float(i % base);
    }
    return r;
}

glm::vec2 taaJitter(uint32_t frame, uint32_t length) {
    uint32_t i = frame % std::max(length, 1u) + 1;  // Halton's point 0 is (0, 0): start at 1
    return {halton(i, 2) - 0.5f, halton(i, 3) - 0.5f};
}

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kStateFormat = VK_FORMAT_R16G16_SFLOAT;  // distance from the camera, weight held

// Push constants from this frame's values and the live settings (read when recorded).
shader::TaaPush taaPush(const FrameInputs& f, const TaaSettings& s, bool historyValid) {
    shader::TaaPush p{};
    p.viewToPrevView = f.params.prevView * f.invView;
    p.proj = {f.proj[0][0], f.proj[1][1], f.proj[2][2], f.proj[3][2]};
    p.renderSize = {f.width, f.height};
    p.outputSize = {f.outputWidth, f.outputHeight};
    p.jitter = f.params.jitter;
    p.minBlend = s.minBlend;
    p.depthTolerance = s.depthTolerance;
    p.gamma = s.gamma;
    p.flags = (historyValid && f.params.hasPrevious ? shader::TAA_HISTORY : 0u) | (s.depthRejection ? shader::TAA_DEPTH_REJECTION : 0u) |
              (f.width != f.outputWidth || f.height != f.outputHeight ? shader::TAA_UPSCALE : 0u);
    return p;
}

struct ResolveOutputs {
    graph::ResourceId color = -1, state = -1;  // linear HDR for the chain; distance and weight held
    graph::ResourceId history = -1;            // the result tone-mapped: the next frame's history
};

ResolveOutputs addResolve(PostContext& pc, graph::ResourceId hdr, const TaaSettings& s, const HistoryHandle& color,
                          const HistoryHandle& state) {
    const FrameInputs* fp = &pc.frame;
    const TaaSettings* sp = &s;
    const uint32_t ow = pc.frame.outputWidth, oh = pc.frame.outputHeight;
    const gpu::Pipeline& pipe = pc.pipelines.compute({"post/taa.hlsl",
                                                      "main",
                                                      VK_SHADER_STAGE_COMPUTE_BIT,
                                                      {{"NEIGHBOURHOOD", std::to_string(int(s.variant))},
                                                       {"HISTORY_FILTER", s.historyFilter == TaaHistoryFilter::bilinear ? "0" : "1"}}},
                                                     sizeof(shader::TaaPush));
    gpu::Context* ctx = &pc.ctx;
    VkSampler linear = pc.samplers.linearClamp.handle();
    graph::ResourceId depth = pc.frame.depth, velocity = pc.frame.velocity;
    ResolveOutputs out;
    pc.graph
        .addPass("taa.resolve", graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : {hdr, depth, velocity, color.previous, state.previous}) b.read(r);
                     out.color = b.create("taa.hdr", ow, oh, kColorFormat, graph::Usage::StorageWrite);
                     out.state = b.create("taa.state", ow, oh, kStateFormat, graph::Usage::StorageWrite);
                     out.history = b.create("taa.tonemapped", ow, oh, kColorFormat, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors()
                .sampled(0, p.image(hdr).view())
                .sampled(1, p.image(depth).view())
                .sampled(2, p.image(velocity).view())
                .sampled(3, p.image(color.previous).view())
                .sampled(4, p.image(state.previous).view())
                .sampler(5, linear)
                .storage(6, p.image(out.color).view())
                .storage(7, p.image(out.state).view())
                .storage(8, p.image(out.history).view())
                .push(*ctx, p.cmd, pipe);
            shader::TaaPush push = taaPush(*fp, *sp, *color.valid && *state.valid);
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, ow, oh);
        });
    return out;
}

}  // namespace

graph::ResourceId addTaa(PostContext& pc, graph::ResourceId hdr, const TaaSettings& s) {
    const uint32_t ow = pc.frame.outputWidth, oh = pc.frame.outputHeight;
    HistoryHandle color = readHistory(pc, "taa.color", ow, oh, kColorFormat);
    HistoryHandle state = readHistory(pc, "taa.state", ow, oh, kStateFormat);
    ResolveOutputs r = addResolve(pc, hdr, s, color, state);
    keepHistory(pc, "taa.color", color, r.history);
    keepHistory(pc, "taa.state", state, r.state);
    if (!s.sharpen) return r.color;
    using Push = shader::TaaSharpenPush;
    const gpu::Pipeline& sharpen = pc.pipelines.compute({"post/taa_sharpen.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    const TaaSettings* sp = &s;
    return addFullscreenPass(pc, "taa.sharpen", sharpen, {r.color}, "taa.sharpened", ow, oh, kColorFormat, pushWhenRecorded([sp, ow, oh] {
                                 return Push{{ow, oh}, sp->sharpness};
                             }));
}

static glm::vec2 jitterOf(const EffectSettings& e, uint32_t frame, float scale) {
    const TaaSettings& s = settingsAs<TaaSettings>(e);
    // Fewer render pixels per output pixel need more phases to cover each output pixel as densely.
    auto length = uint32_t(std::lround(float(s.jitterSamples) / (scale * scale)));
    return taaJitter(frame, std::min(length, 1024u));
}

Effect taaEffect() {
    Effect e = makeEffect<TaaSettings>("taa", Stage::Hdr,
                                       "temporal anti-aliasing and upscaling (Karis 2014): jittered frames accumulated along motion",
                                       "variant", addTaa);
    e.antiAliasing = true;
    e.upscales = true;
    e.jitter = jitterOf;
    // A single frame of TAA is its first, unaccumulated frame: the variants are compared over
    // many frames in the temporal study, not by the bench's one-frame timing.
    e.comparison.note = "one frame: the cost, not the accumulation";
    return e;
}

}  // namespace afterglow::post
