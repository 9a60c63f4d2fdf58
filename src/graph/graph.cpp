#include "graph/graph.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "core/error.h"

namespace afterglow::graph {

ResourceId PassBuilder::create(const std::string& name, uint32_t width, uint32_t height, VkFormat format, Usage firstUse, uint32_t mips,
                               VkSampleCountFlagBits samples) {
    if (g_.find(name) >= 0) throw Error("graph", fmt::format("resource '{}' declared twice", name));
    ResourceDecl d;
    d.name = name;
    d.format = format;
    d.width = std::max(1u, width);
    d.height = std::max(1u, height);
    d.mips = mips;
    d.samples = samples;
    g_.resources_.push_back(d);
    g_.images_.push_back(nullptr);
    ResourceId id = ResourceId(g_.resources_.size() - 1);
    write(id, firstUse);
    return id;
}

void PassBuilder::read(ResourceId r, Usage u) { g_.passes_[size_t(pass_)].accesses.push_back({r, u}); }
void PassBuilder::write(ResourceId r, Usage u) { g_.passes_[size_t(pass_)].accesses.push_back({r, u}); }
void PassBuilder::sideEffect() { g_.passes_[size_t(pass_)].sideEffect = true; }

void PassBuilder::viewAs(ResourceId r, ViewAs v) { g_.resources_[size_t(r)].viewAs = v; }

gpu::Image& PassContext::image(ResourceId r) const { return graph.image(r); }

RenderGraph::~RenderGraph() {
    owned_.clear();
    for (size_t i = 0; i < memory_.size(); ++i) ctx_.free(memory_[i], memorySizes_[i]);
    if (queries_) vkDestroyQueryPool(ctx_.device(), queries_, nullptr);
}

ResourceId RenderGraph::import(const std::string& name, gpu::Image& image, VkImageLayout layout) {
    ResourceDecl d;
    d.name = name;
    d.format = image.desc().format;
    d.width = image.desc().width;
    d.height = image.desc().height;
    d.mips = image.desc().mips;
    d.samples = image.desc().samples;
    d.imported = true;
    d.importedLayout = layout;
    resources_.push_back(d);
    images_.push_back(&image);
    return ResourceId(resources_.size() - 1);
}

PassRecord& RenderGraph::addPass(const std::string& name, PassKind kind, const std::function<void(PassBuilder&)>& setup) {
    if (compiled_) throw Error("graph", "addPass after compile");
    passes_.push_back({name, kind, {}, false});
    records_.emplace_back();
    PassBuilder b(*this, int(passes_.size() - 1));
    setup(b);
    return records_.back();
}

ResourceId RenderGraph::find(const std::string& name) const {
    for (size_t i = 0; i < resources_.size(); ++i)
        if (resources_[i].name == name) return ResourceId(i);
    return -1;
}

gpu::Image& RenderGraph::image(ResourceId r) {
    if (r < 0 || size_t(r) >= images_.size() || !images_[size_t(r)])
        throw Error("graph", fmt::format("resource {} has no image (culled or not compiled)", r));
    return *images_[size_t(r)];
}

void RenderGraph::compile(bool alias) {
    plan_ = compilePlan(resources_, passes_, alias);
    // Create transient images, then give each memory slot one allocation as large as its
    // largest member, bound at offset 0 to every member.
    std::vector<std::vector<size_t>> slots(size_t(plan_.slotCount));
    for (size_t r = 0; r < resources_.size(); ++r) {
        if (plan_.aliasSlot[r] < 0) continue;
        const ResourceDecl& d = resources_[r];
        gpu::ImageDesc desc;
        desc.format = d.format;
        desc.width = d.width;
        desc.height = d.height;
        desc.mips = d.mips;
        desc.samples = d.samples;
        desc.usage = plan_.imageUsage[r];
        owned_.push_back(std::make_unique<gpu::Image>(ctx_, desc, true));
        images_[r] = owned_.back().get();
        slots[size_t(plan_.aliasSlot[r])].push_back(r);
    }
    for (auto& members : slots) {
        VkMemoryRequirements req{0, 1, ~0u};
        for (size_t r : members) {
            VkMemoryRequirements m = images_[r]->memoryRequirements();
            req.size = std::max(req.size, m.size);
            req.alignment = std::max(req.alignment, m.alignment);
            req.memoryTypeBits &= m.memoryTypeBits;
        }
        if (req.memoryTypeBits == 0) {
            // Incompatible memory types: give each its own allocation.
            for (size_t r : members) {
                VkMemoryRequirements m = images_[r]->memoryRequirements();
                memory_.push_back(ctx_.allocate(m, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT));
                memorySizes_.push_back(m.size);
                allocatedBytes_ += m.size;
                images_[r]->bindMemory(memory_.back(), 0);
            }
            continue;
        }
        memory_.push_back(ctx_.allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT));
        memorySizes_.push_back(req.size);
        allocatedBytes_ += req.size;
        for (size_t r : members) images_[r]->bindMemory(memory_.back(), 0);
    }
    if (ctx_.timestampsSupported() && !plan_.order.empty()) {
        VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = uint32_t(plan_.order.size() * 2);
        gpu::check(vkCreateQueryPool(ctx_.device(), &qi, nullptr, &queries_), "vkCreateQueryPool");
    }
    compiled_ = true;
}

void RenderGraph::recordPass(VkCommandBuffer cmd, size_t pos, bool timestamps) {
    size_t pi = size_t(plan_.order[pos]);
    const auto& barriers = plan_.barriers[pi];
    if (!barriers.empty()) {
        std::vector<VkImageMemoryBarrier2> bs;
        for (const Barrier& b : barriers) {
            gpu::Image& img = image(b.resource);
            VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
            ib.srcStageMask = b.srcStage;
            ib.srcAccessMask = b.srcAccess;
            ib.dstStageMask = b.dstStage;
            ib.dstAccessMask = b.dstAccess;
            ib.oldLayout = b.oldLayout;
            ib.newLayout = b.newLayout;
            ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            ib.image = img.handle();
            ib.subresourceRange = {img.aspect(), 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
            bs.push_back(ib);
        }
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.imageMemoryBarrierCount = uint32_t(bs.size());
        dep.pImageMemoryBarriers = bs.data();
        vkCmdPipelineBarrier2(cmd, &dep);
    }
    if (timestamps) vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries_, uint32_t(pos * 2));
    if (!records_[pi].record) throw Error("graph", fmt::format("pass '{}' has no execute function", passes_[pi].name));
    PassContext pc{cmd, *this};
    records_[pi].record(pc);
    if (timestamps) vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, queries_, uint32_t(pos * 2 + 1));
}

void RenderGraph::execute(VkCommandBuffer cmd) {
    if (!compiled_) throw Error("graph", "execute before compile");
    if (queries_) vkCmdResetQueryPool(cmd, queries_, 0, uint32_t(plan_.order.size() * 2));
    for (size_t pos = 0; pos < plan_.order.size(); ++pos) recordPass(cmd, pos, queries_ != VK_NULL_HANDLE);
}

uint64_t RenderGraph::passBytes(const PassDecl& pd) const {
    uint64_t bytes = 0;
    for (const Access& a : pd.accesses) bytes += resources_[size_t(a.resource)].bytes();
    return bytes;
}

std::vector<PassTiming> RenderGraph::executeSerial() {
    if (!compiled_) throw Error("graph", "execute before compile");
    std::vector<PassTiming> out;
    for (size_t pos = 0; pos < plan_.order.size(); ++pos) {
        auto t0 = std::chrono::steady_clock::now();
        ctx_.submitAndWait([&](VkCommandBuffer cmd) { recordPass(cmd, pos, false); });
        double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const PassDecl& pd = passes_[size_t(plan_.order[pos])];
        out.push_back({pd.name, ms, passBytes(pd)});
    }
    return out;
}

std::vector<PassTiming> RenderGraph::timings() const {
    std::vector<PassTiming> out;
    if (!queries_) return out;
    std::vector<uint64_t> ts(plan_.order.size() * 2);
    gpu::check(vkGetQueryPoolResults(ctx_.device(), queries_, 0, uint32_t(ts.size()), ts.size() * 8, ts.data(), 8,
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
               "vkGetQueryPoolResults");
    for (size_t pos = 0; pos < plan_.order.size(); ++pos) {
        double ns = double(ts[pos * 2 + 1] - ts[pos * 2]) * ctx_.timestampPeriodNs();
        const PassDecl& pd = passes_[size_t(plan_.order[pos])];
        out.push_back({pd.name, ns / 1e6, passBytes(pd)});
    }
    return out;
}

}  // namespace afterglow::graph
