// The fused pass of consecutive per-pixel effects (post/registry.h, Pointwise): one shader made
// from the steps' HLSL functions, their parameters uploaded into one buffer by the command buffer
// itself, so a frame still being rendered keeps its own values.
#include <fmt/format.h>

#include "post/pointwise_push.hlsli"
#include "post/registry.h"

namespace afterglow::post {

namespace {

constexpr uint32_t kMaxVectors = 256;  // float4 parameters of one fused pass (4 KiB)

std::string passName(const std::vector<PointwiseStep>& steps) {
    std::string name;
    for (const PointwiseStep& s : steps) name += (name.empty() ? "" : "+") + s.effect->name;
    return name;
}

// The includes and the POINTWISE_STEPS macro; images are bound from binding 3 on, in step order.
std::string prelude(const std::vector<PointwiseStep>& steps) {
    std::string text = "#include \"post/pointwise_common.hlsli\"\n";
    std::string calls;
    uint32_t at = 0, binding = 3;
    for (const PointwiseStep& s : steps) {
        const Pointwise& p = *s.effect->pointwise;
        for (const std::string& b : p.bindings) text += fmt::format("#define {} {}\n", b, binding++);
        text += fmt::format("#include \"{}\"\n", p.include);
        calls += fmt::format(" c = {}(c, p, {}u);", p.function, at);
        at += p.vectors;
    }
    return text + "#define POINTWISE_STEPS(c, p)" + calls + "\n";
}

// Writes the steps' parameters into `buf` inside the command buffer: after every earlier read of
// it (an earlier frame's, or another fused pass of this one), before this pass reads them.
void uploadParams(VkCommandBuffer cmd, VkBuffer buf, const std::vector<glm::vec4>& values) {
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vkCmdUpdateBuffer(cmd, buf, 0, values.size() * sizeof(glm::vec4), values.data());
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                       VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

}  // namespace

graph::ResourceId addPointwisePass(PostContext& pc, graph::ResourceId input, const std::vector<PointwiseStep>& steps) {
    const std::string name = passName(steps);
    uint32_t vectors = 0;
    std::vector<graph::ResourceId> images;
    for (const PointwiseStep& s : steps) {
        const Pointwise& p = *s.effect->pointwise;
        vectors += p.vectors;
        std::vector<graph::ResourceId> own = p.images ? p.images(pc, *s.settings) : std::vector<graph::ResourceId>{};
        if (own.size() != p.bindings.size()) throw Error(s.effect->name, "made a different number of images than it binds");
        images.insert(images.end(), own.begin(), own.end());
    }
    if (vectors > kMaxVectors) throw Error(name, fmt::format("the steps need {} parameters; a fused pass holds {}", vectors, kMaxVectors));
    using Push = shader::PointwisePush;
    gpu::ShaderSource src{"post/pointwise.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}, prelude(steps)};
    const gpu::Pipeline& pipe = pc.pipelines.compute(src, sizeof(Push));
    VkBuffer params = pc.state.buffer("pointwise." + name, kMaxVectors * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT).handle();
    const graph::ResourceDecl& in = pc.graph.resource(input);
    const uint32_t w = in.width, h = in.height;
    const VkFormat format = in.format;
    gpu::Context* ctx = &pc.ctx;
    const FrameInputs* frame = &pc.frame;
    // What recording needs, copied: registry entries may move when effects are registered.
    struct Recorded {
        std::function<void(const EffectSettings&, const FrameInputs&, glm::vec4*)> params;
        uint32_t vectors;
        const EffectSettings* settings;
    };
    std::vector<Recorded> recorded;
    for (const PointwiseStep& s : steps) recorded.push_back({s.effect->pointwise->params, s.effect->pointwise->vectors, s.settings});
    graph::ResourceId out = -1;
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(input);
                     for (graph::ResourceId r : images) b.read(r);
                     out = b.create(name, w, h, format, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            std::vector<glm::vec4> values(std::max(vectors, 1u), glm::vec4(0.0f));
            uint32_t at = 0;
            for (const Recorded& r : recorded) {
                r.params(*r.settings, *frame, values.data() + at);
                at += r.vectors;
            }
            uploadParams(p.cmd, params, values);
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            d.sampled(0, p.image(input).view()).storage(1, p.image(out).view()).buffer(2, params);
            for (size_t i = 0; i < images.size(); ++i) d.sampled(uint32_t(3 + i), p.image(images[i]).view());
            d.push(*ctx, p.cmd, pipe);
            Push push{{w, h}, frame->params.index, 0};
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

}  // namespace afterglow::post
