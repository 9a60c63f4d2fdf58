#pragma once
// The render graph on the device: passes declared with a setup function (what they read, write
// and create, by name) and an execute function (commands with concrete handles). compile()
// culls, orders, derives barriers, allocates transient images with aliasing; execute() records
// everything with a GPU timestamp pair around each pass.
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "gpu/resources.h"
#include "graph/plan.h"

namespace afterglow::graph {

class RenderGraph;

class PassBuilder {
public:
    // A new transient image, written by this pass.
    ResourceId create(const std::string& name, uint32_t width, uint32_t height, VkFormat format, Usage firstUse, uint32_t mips = 1,
                      VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
    void read(ResourceId r, Usage u = Usage::Sampled);
    void write(ResourceId r, Usage u);
    void sideEffect();  // never culled (readback, present)
    // How debug views show `r` when its format alone does not say (e.g. a confidence in alpha).
    void viewAs(ResourceId r, ViewAs v);

private:
    friend class RenderGraph;
    PassBuilder(RenderGraph& g, int pass) : g_(g), pass_(pass) {}
    RenderGraph& g_;
    int pass_;
};

struct PassContext {
    VkCommandBuffer cmd;
    RenderGraph& graph;
    gpu::Image& image(ResourceId r) const;
};

// What addPass returns. Its execute() takes the recording function; since C++17 sequences the
// call's object before its argument, that lambda is built after setup ran and captures the
// resource ids setup assigned:  graph.addPass("x", kind, setup).execute([=](PassContext& p) {...});
struct PassRecord {
    std::function<void(PassContext&)> record;
    void execute(std::function<void(PassContext&)> f) { record = std::move(f); }
};

struct PassTiming {
    std::string name;
    double ms;
    uint64_t bytes = 0;  // image bytes the pass reads plus writes (its memory-traffic floor)
};

class RenderGraph {
public:
    explicit RenderGraph(gpu::Context& ctx) : ctx_(ctx) {}
    ~RenderGraph();
    RenderGraph(const RenderGraph&) = delete;
    RenderGraph& operator=(const RenderGraph&) = delete;

    // An image owned elsewhere, arriving in `layout`; it is left in its last used layout
    // (lastLayout() tells which).
    ResourceId import(const std::string& name, gpu::Image& image, VkImageLayout layout);
    // How debug views show `r` (as PassBuilder::viewAs, for an imported image).
    void viewAs(ResourceId r, ViewAs v) { resources_[size_t(r)].viewAs = v; }
    PassRecord& addPass(const std::string& name, PassKind kind, const std::function<void(PassBuilder&)>& setup);

    void compile(bool alias = true);
    void execute(VkCommandBuffer cmd);
    // Each pass in its own submission, waited for, timed on the host. For CPU devices (lavapipe),
    // whose timestamps do not bracket compute work; returns wall ms per pass.
    std::vector<PassTiming> executeSerial();
    // After the command buffer has completed.
    std::vector<PassTiming> timings() const;

    const ResourceDecl& resource(ResourceId r) const { return resources_[size_t(r)]; }
    size_t resourceCount() const { return resources_.size(); }
    gpu::Image& image(ResourceId r);
    ResourceId find(const std::string& name) const;  // -1 if absent
    const Plan& plan() const { return plan_; }
    std::string text() const { return planToText(resources_, passes_, plan_); }
    std::string dot() const { return planToDot(resources_, passes_, plan_); }
    uint64_t transientBytesAllocated() const { return allocatedBytes_; }
    uint64_t transientBytesWithoutAliasing() const { return plan_.transientBytesWithoutAliasing; }

private:
    friend class PassBuilder;
    void recordPass(VkCommandBuffer cmd, size_t pos, bool timestamps);
    uint64_t passBytes(const PassDecl& pd) const;  // what it reads plus writes
    gpu::Context& ctx_;
    std::vector<ResourceDecl> resources_;
    std::vector<PassDecl> passes_;
    std::deque<PassRecord> records_;
    std::vector<gpu::Image*> images_;                 // per resource
    std::vector<std::unique_ptr<gpu::Image>> owned_;  // transient images
    std::vector<VkDeviceMemory> memory_;
    std::vector<VkDeviceSize> memorySizes_;
    uint64_t allocatedBytes_ = 0;
    Plan plan_;
    bool compiled_ = false;
    VkQueryPool queries_ = VK_NULL_HANDLE;
};

}  // namespace afterglow::graph
