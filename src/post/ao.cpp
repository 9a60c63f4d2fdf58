#include "post/ao.h"

#include <algorithm>
#include <string>

#include "post/ao_push.hlsli"

namespace afterglow::post {

namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_R32_SFLOAT;      // view units in front of the camera
constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16_SFLOAT;  // octahedral, as the G-buffer's
constexpr VkFormat kAoFormat = VK_FORMAT_R16_SFLOAT;         // visibility while it is worked on
constexpr VkFormat kHistoryFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kVisibilityFormat = VK_FORMAT_R16G16_SFLOAT;  // what lighting reads

// Where occlusion is computed: the G-buffer's size, or half of it.
struct AoSizes {
    uint32_t fullW, fullH, w, h;
    float scale;
};

AoSizes sizesOf(const FrameInputs& f, const AoSettings& s) {
    if (!s.halfResolution) return {f.width, f.height, f.width, f.height, 1.0f};
    return {f.width, f.height, (f.width + 1) / 2, (f.height + 1) / 2, 2.0f};
}

glm::vec4 projParams(const glm::mat4& p) { return {p[0][0], p[1][1], p[2][2], p[3][2]}; }

shader::AoPush aoPush(const FrameInputs& f, const AoSettings& s, const AoSizes& z) {
    shader::AoPush p{};
    p.proj = projParams(f.proj);
    p.fullSize = {z.fullW, z.fullH};
    p.aoSize = {z.w, z.h};
    p.scale = z.scale;
    p.radius = s.radius;
    p.falloff = s.gtao.falloff;
    p.thickness = s.gtao.thickness;
    p.bias = s.ssao.bias;
    p.count = uint32_t(s.variant == AoVariant::ssao ? s.ssao.samples : s.gtao.slices);
    p.steps = uint32_t(s.gtao.steps);
    // The noise moves with the frame only when frames are accumulated; else the image is still.
    p.frame = s.temporal && f.accumulates ? f.params.index : 0u;
    p.intensity = s.intensity;
    p.power = s.power;
    p.flags = s.specularOcclusion ? shader::AO_SPECULAR_OCCLUSION : 0u;
    return p;
}

// Push constants made when the pass is recorded, from that frame's camera and the live settings.
PushFn livePush(const PostContext& pc, const AoSettings& s, const AoSizes& z) {
    const FrameInputs* fp = &pc.frame;
    const AoSettings* sp = &s;
    return pushWhenRecorded([fp, sp, z] { return aoPush(*fp, *sp, z); });
}

const gpu::Pipeline& aoPipeline(PostContext& pc, const std::string& file, std::vector<std::pair<std::string, std::string>> defines,
                                uint32_t pushBytes = sizeof(shader::AoPush)) {
    return pc.pipelines.compute({"post/" + file, "main", VK_SHADER_STAGE_COMPUTE_BIT, std::move(defines)}, pushBytes);
}

std::string samplesDefine(const FrameInputs& f) { return std::to_string(f.samples); }

struct Prepared {
    graph::ResourceId depth = -1, normal = -1;
};

// The G-buffer's depth (linear) and normal at the AO's resolution: what every later pass reads.
Prepared addPrepare(PostContext& pc, const AoSettings& s, const AoSizes& z) {
    const gpu::Pipeline& pipe = aoPipeline(pc, "ao_prepare.hlsl", {{"GBUFFER_SAMPLES", samplesDefine(pc.frame)}});
    PushFn push = livePush(pc, s, z);
    gpu::Context* ctx = &pc.ctx;
    const graph::ResourceId depth = pc.frame.depth, normal = pc.frame.normal;
    Prepared out;
    pc.graph
        .addPass("ao.prepare", graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(depth);
                     b.read(normal);
                     out.depth = b.create("ao.depth", z.w, z.h, kDepthFormat, graph::Usage::StorageWrite);
                     out.normal = b.create("ao.normal", z.w, z.h, kNormalFormat, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors()
                .sampled(0, p.image(depth).view())
                .sampled(1, p.image(normal).view())
                .storage(2, p.image(out.depth).view())
                .storage(3, p.image(out.normal).view())
                .push(*ctx, p.cmd, pipe);
            std::array<uint8_t, gpu::kPushConstantBytes> data{};
            gpu::pushConstants(p.cmd, pipe, data.data(), push(data.data()));
            gpu::dispatch2D(p.cmd, z.w, z.h);
        });
    return out;
}

// Accumulates `raw` over frames through the history "ao.history" (AO resolution).
graph::ResourceId addTemporal(PostContext& pc, const AoSettings& s, const AoSizes& z, const Prepared& prep, graph::ResourceId raw) {
    using Push = shader::AoTemporalPush;
    const gpu::Pipeline& pipe = aoPipeline(pc, "ao_temporal.hlsl", {{"GBUFFER_SAMPLES", samplesDefine(pc.frame)}}, sizeof(Push));
    HistoryHandle h = readHistory(pc, "ao.history", z.w, z.h, kHistoryFormat);
    const FrameInputs* fp = &pc.frame;
    const AoSettings* sp = &s;
    const bool* valid = h.valid;
    graph::ResourceId out = addFullscreenPass(pc, "ao.temporal", pipe, {raw, prep.depth, pc.frame.velocity, h.previous}, "ao.accumulated",
                                              z.w, z.h, kHistoryFormat, pushWhenRecorded([fp, sp, z, valid] {
                                                  Push p{};
                                                  p.viewToPrevView = fp->params.prevView * fp->invView;
                                                  p.proj = projParams(fp->proj);
                                                  p.fullSize = {z.fullW, z.fullH};
                                                  p.aoSize = {z.w, z.h};
                                                  p.scale = z.scale;
                                                  p.minBlend = 1.0f / float(sp->temporalFrames);
                                                  p.flags = *valid && fp->params.hasPrevious ? shader::AO_HISTORY : 0u;
                                                  return p;
                                              }));
    keepHistory(pc, "ao.history", h, out);
    return out;
}

// One blur pass, or with `final` the last one, writing what lighting reads (× `previous`).
graph::ResourceId addDenoise(PostContext& pc, const AoSettings& s, const AoSizes& z, const Prepared& prep, graph::ResourceId in, int index,
                             bool final, graph::ResourceId previous) {
    const bool blur = s.denoisePasses > 0, hasPrevious = final && previous >= 0;
    const gpu::Pipeline& pipe = aoPipeline(
        pc, "ao_denoise.hlsl", {{"BLUR", blur ? "1" : "0"}, {"FINAL", final ? "1" : "0"}, {"HAS_PREVIOUS", hasPrevious ? "1" : "0"}});
    std::vector<graph::ResourceId> inputs{in, prep.depth, prep.normal};
    if (hasPrevious) inputs.push_back(previous);
    if (final)
        return addFullscreenPass(pc, "ao.denoise", pipe, inputs, "ao.visibility", z.w, z.h, kVisibilityFormat, livePush(pc, s, z),
                                 graph::ViewAs::Gray);
    return addFullscreenPass(pc, "ao.denoise" + std::to_string(index), pipe, inputs, "ao.blurred" + std::to_string(index), z.w, z.h,
                             kAoFormat, livePush(pc, s, z), graph::ViewAs::Gray);
}

// From half resolution to the G-buffer's, writing what lighting reads (× `previous`).
graph::ResourceId addUpsample(PostContext& pc, const AoSettings& s, const AoSizes& z, const Prepared& prep, graph::ResourceId in,
                              graph::ResourceId previous) {
    const gpu::Pipeline& pipe =
        aoPipeline(pc, "ao_upsample.hlsl", {{"GBUFFER_SAMPLES", samplesDefine(pc.frame)}, {"HAS_PREVIOUS", previous >= 0 ? "1" : "0"}});
    std::vector<graph::ResourceId> inputs{pc.frame.depth, pc.frame.normal, in, prep.depth};
    if (previous >= 0) inputs.push_back(previous);
    return addFullscreenPass(pc, "ao.upsample", pipe, inputs, "ao.visibility", z.fullW, z.fullH, kVisibilityFormat, livePush(pc, s, z),
                             graph::ViewAs::Gray);
}

}  // namespace

graph::ResourceId addAo(PostContext& pc, graph::ResourceId previous, const AoSettings& s) {
    const AoSizes z = sizesOf(pc.frame, s);
    Prepared prep = addPrepare(pc, s, z);
    const bool gtao = s.variant == AoVariant::gtao;
    const gpu::Pipeline& occlusion = aoPipeline(pc, gtao ? "ao_gtao.hlsl" : "ao_ssao.hlsl", {});
    graph::ResourceId ao = addFullscreenPass(pc, gtao ? "ao.gtao" : "ao.ssao", occlusion, {prep.depth, prep.normal}, "ao.raw", z.w, z.h,
                                             kAoFormat, livePush(pc, s, z), graph::ViewAs::Gray);
    if (s.temporal && pc.frame.accumulates) ao = addTemporal(pc, s, z, prep, ao);
    // At full resolution the last blur (or, with none, a pass that only maps) writes the output.
    const int passes = std::max(s.denoisePasses, s.halfResolution ? 0 : 1);
    for (int i = 0; i < passes; ++i) ao = addDenoise(pc, s, z, prep, ao, i, !s.halfResolution && i == passes - 1, previous);
    return s.halfResolution ? addUpsample(pc, s, z, prep, ao, previous) : ao;
}

Effect aoEffect() {
    return makeEffect<AoSettings>("ao", Stage::Scene,
                                  "ambient occlusion of the ambient and image-based light: ssao (Crytek 2007) or gtao (Jimenez 2016)",
                                  "variant", addAo);
}

}  // namespace afterglow::post
