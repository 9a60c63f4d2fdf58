#include "support/post_harness.h"

#include <cstring>
#include <glm/gtc/packing.hpp>

namespace afterglow::test {

std::vector<float> runEffect(const std::vector<float>& hdr, uint32_t w, uint32_t h,
                             const std::function<graph::ResourceId(post::PostContext&, graph::ResourceId)>& effect, int frames,
                             uint32_t frameIndex, const PrepareFrame& prepare) {
    gpu::Context& ctx = context();
    gpu::PipelineCache pipelines(ctx, compiler());
    gpu::Samplers samplers(ctx);
    post::PostState state(ctx);
    gpu::ImageDesc d;
    d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    d.width = w;
    d.height = h;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image input(ctx, d);
    std::vector<uint16_t> half(hdr.size());
    for (size_t i = 0; i < hdr.size(); ++i) half[i] = glm::packHalf1x16(hdr[i]);
    gpu::uploadImage(ctx, input, {reinterpret_cast<const uint8_t*>(half.data()), half.size() * 2});

    post::FrameInputs fi;
    fi.width = w;
    fi.height = h;
    fi.outputWidth = w;
    fi.outputHeight = h;
    graph::RenderGraph g(ctx);
    graph::ResourceId in = g.import("input", input, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    fi.hdr = in;
    fi.params.index = frameIndex;
    if (prepare) prepare(g, fi);
    post::PostContext pc{ctx, state, pipelines, samplers, g, fi};
    graph::ResourceId out = effect(pc, in);
    VkFormat fmt = g.resource(out).format;
    uint32_t bpp = fmt == VK_FORMAT_R8G8B8A8_UNORM ? 4 : 8;
    gpu::Buffer readback(ctx, size_t(w) * h * bpp, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    g.addPass("readback", graph::PassKind::Transfer, [&](graph::PassBuilder& b) {
         b.read(out, graph::Usage::TransferSrc);
         b.sideEffect();
     }).execute([&](graph::PassContext& p) {
        VkBufferImageCopy c{};
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        c.imageExtent = {w, h, 1};
        vkCmdCopyImageToBuffer(p.cmd, p.image(out).handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &c);
    });
    g.compile();
    for (int i = 0; i < frames; ++i) ctx.submitAndWait([&](VkCommandBuffer cmd) { g.execute(cmd); });
    std::vector<float> result(size_t(w) * h * 4);
    if (bpp == 4) {
        const uint8_t* p = static_cast<const uint8_t*>(readback.mapped());
        for (size_t i = 0; i < result.size(); ++i) result[i] = p[i] / 255.0f;
    } else {
        const uint16_t* p = static_cast<const uint16_t*>(readback.mapped());
        for (size_t i = 0; i < result.size(); ++i) result[i] = glm::unpackHalf1x16(p[i]);
    }
    return result;
}

std::vector<float> runPointwise(const std::vector<float>& hdr, uint32_t w, uint32_t h,
                                const std::vector<std::pair<std::string, const post::EffectSettings*>>& steps, uint32_t frameIndex) {
    std::vector<post::PointwiseStep> list;
    for (auto& [name, settings] : steps) list.push_back({post::findEffect(name), settings});
    return runEffect(
        hdr, w, h, [&](post::PostContext& pc, graph::ResourceId r) { return post::addPointwisePass(pc, r, list); }, 1, frameIndex);
}

std::vector<float> uniformImage(uint32_t w, uint32_t h, glm::vec3 c) {
    std::vector<float> img;
    img.reserve(size_t(w) * h * 4);
    for (size_t i = 0; i < size_t(w) * h; ++i) img.insert(img.end(), {c.r, c.g, c.b, 1.0f});
    return img;
}

}  // namespace afterglow::test
