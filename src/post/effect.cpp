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

History& PostState::history(const std::string& name, uint32_t w, uint32_t h, VkFormat format) {
    History* hist = nullptr;
    for (auto& [n, hp] : histories_)
        if (n == name) hist = hp.get();
    if (!hist) hist = histories_.emplace_back(name, std::make_unique<History>()).second.get();
    const gpu::Image* img = hist->image.get();
    if (img && img->desc().width == w && img->desc().height == h && img->desc().format == format) return *hist;
    gpu::ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    vkDeviceWaitIdle(ctx_.device());  // the old image may still be read by a frame in flight
    hist->image = std::make_unique<gpu::Image>(ctx_, d);
    hist->valid = false;
    gpu::Image& fresh = *hist->image;
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, fresh, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkClearColorValue zero{};
        VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, fresh.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &all);
    });
    return *hist;
}

gpu::Image* PostState::findImage(const std::string& name) {
    for (auto& [n, img] : images_)
        if (n == name) return img.get();
    return nullptr;
}

gpu::Image& PostState::image(const std::string& name, const gpu::ImageDesc& d, std::span<const uint8_t> pixels) {
    if (gpu::Image* img = findImage(name)) return *img;
    gpu::ImageDesc desc = d;
    desc.usage |= VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    auto img = std::make_unique<gpu::Image>(ctx_, desc);
    gpu::uploadImage(ctx_, *img, pixels);  // leaves it in READ_ONLY_OPTIMAL
    images_.emplace_back(name, std::move(img));
    return *images_.back().second;
}

HistoryHandle readHistory(PostContext& pc, const std::string& name, uint32_t w, uint32_t h, VkFormat format) {
    History& hist = pc.state.history(name, w, h, format);
    HistoryHandle hh;
    hh.history = &hist;
    hh.valid = &hist.valid;
    hh.previous = pc.graph.import(name + ".history", *hist.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    return hh;
}

void keepHistory(PostContext& pc, const std::string& name, const HistoryHandle& hh, graph::ResourceId current) {
    History* hist = hh.history;
    graph::ResourceId prev = hh.previous;
    pc.graph
        .addPass(name + ".keep", graph::PassKind::Transfer,
                 [&](graph::PassBuilder& b) {
                     b.read(current, graph::Usage::TransferSrc);
                     b.write(prev, graph::Usage::TransferDst);
                     b.sideEffect();
                 })
        .execute([=](graph::PassContext& p) {
            const gpu::ImageDesc& d = hist->image->desc();
            VkImageCopy c{};
            c.srcSubresource = c.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            c.extent = {d.width, d.height, 1};
            vkCmdCopyImage(p.cmd, p.image(current).handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, p.image(prev).handle(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &c);
            hist->valid = true;  // from the next frame's recording on
        });
}

graph::ResourceId addFullscreenPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe,
                                    const std::vector<graph::ResourceId>& inputs, const std::string& output, uint32_t w, uint32_t h,
                                    VkFormat format, PushFn push, graph::ViewAs viewAs) {
    graph::ResourceId out = -1;
    gpu::Context* ctx = &pc.ctx;
    VkSampler sampler = pc.samplers.linearClamp.handle();
    pc.graph
        .addPass(name, graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (graph::ResourceId r : inputs) b.read(r);
                     out = b.create(output, w, h, format, graph::Usage::StorageWrite);
                     b.viewAs(out, viewAs);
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
