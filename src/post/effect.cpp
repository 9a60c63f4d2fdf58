#include "post/effect.h"

#include <cstring>

namespace afterglow::post {

gpu::Buffer& PostState::buffer(const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage) {
    for (auto& [n, b] : buffers_)
        if (n == name) return *b;
    auto b = std::make_unique<gpu::Buffer>(ctx_, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    VkBuffer h = b->handle();
    ctx_.submitAndWait([&](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, h, 0, VK_WHOLE_SIZE, 0); });
    buffers_.emplace_back(name, std::move(b));
    return *buffers_.back().second;
}

gpu::Buffer* PostState::find(const std::string& name) {
    for (auto& [n, b] : buffers_)
        if (n == name) return b.get();
    return nullptr;
}

std::vector<VkDescriptorType> fullscreenBindings(size_t inputs) {
    std::vector<VkDescriptorType> b(inputs, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE);
    b.push_back(VK_DESCRIPTOR_TYPE_SAMPLER);
    b.push_back(VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    return b;
}

graph::ResourceId addFullscreenPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe,
                                    const std::vector<graph::ResourceId>& inputs, const std::string& output, uint32_t w,
                                    uint32_t h, VkFormat format, PushFn push) {
    graph::ResourceId out = -1;
    gpu::Context* ctx = &pc.ctx;
    VkSampler sampler = pc.samplers.linearClamp.handle();
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : inputs) b.read(r);
                     out = b.create(output, w, h, format, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            for (size_t i = 0; i < inputs.size(); ++i) d.sampled(uint32_t(i), p.image(inputs[i]).view());
            d.sampler(uint32_t(inputs.size()), sampler).storage(uint32_t(inputs.size() + 1), p.image(out).view());
            d.push(*ctx, p.cmd, pipe);
            std::array<uint8_t, gpu::kPushConstantBytes> data{};
            uint32_t bytes = push ? push(data.data()) : 0;
            if (bytes) gpu::pushConstants(p.cmd, pipe, data.data(), bytes);
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

}  // namespace afterglow::post
