#include "graph/plan.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "gpu/resources.h"

namespace afterglow::graph {

uint64_t ResourceDecl::bytes() const {
    uint64_t b = uint64_t(width) * height * gpu::bytesPerPixel(format) * uint64_t(samples);
    return mips > 1 ? b * 4 / 3 : b;
}

bool isWrite(Usage u) {
    return u == Usage::StorageWrite || u == Usage::ColorAttachment || u == Usage::DepthAttachment || u == Usage::TransferDst;
}

const char* usageName(Usage u) {
    switch (u) {
        case Usage::Sampled:
            return "sampled";
        case Usage::StorageWrite:
            return "storage";
        case Usage::ColorAttachment:
            return "color";
        case Usage::DepthAttachment:
            return "depth";
        case Usage::TransferSrc:
            return "copy-src";
        case Usage::TransferDst:
            return "copy-dst";
    }
    return "?";
}

VkImageLayout layoutFor(Usage u, VkFormat) {
    switch (u) {
        case Usage::Sampled:
            return VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL;
        case Usage::StorageWrite:
            return VK_IMAGE_LAYOUT_GENERAL;
        case Usage::ColorAttachment:
        case Usage::DepthAttachment:
            return VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL;
        case Usage::TransferSrc:
            return VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        case Usage::TransferDst:
            return VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    }
    return VK_IMAGE_LAYOUT_GENERAL;
}

VkAccessFlags2 accessFor(Usage u) {
    switch (u) {
        case Usage::Sampled:
            return VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
        case Usage::StorageWrite:
            return VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        case Usage::ColorAttachment:
            return VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT;
        case Usage::DepthAttachment:
            return VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
        case Usage::TransferSrc:
            return VK_ACCESS_2_TRANSFER_READ_BIT;
        case Usage::TransferDst:
            return VK_ACCESS_2_TRANSFER_WRITE_BIT;
    }
    return 0;
}

VkPipelineStageFlags2 stageFor(Usage u, PassKind kind, VkFormat) {
    switch (u) {
        case Usage::Sampled:
        case Usage::StorageWrite:
            return kind == PassKind::Compute ? VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT
                                             : VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
        case Usage::ColorAttachment:
            return VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
        case Usage::DepthAttachment:
            return VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
        case Usage::TransferSrc:
        case Usage::TransferDst:
            return VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
    }
    return VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
}

static VkImageUsageFlags imageUsageFor(Usage u) {
    switch (u) {
        case Usage::Sampled:
            return VK_IMAGE_USAGE_SAMPLED_BIT;
        case Usage::StorageWrite:
            return VK_IMAGE_USAGE_STORAGE_BIT;
        case Usage::ColorAttachment:
            return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
        case Usage::DepthAttachment:
            return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
        case Usage::TransferSrc:
            return VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        case Usage::TransferDst:
            return VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    }
    return 0;
}

namespace {

// Per-resource state as the passes run.
struct State {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 writeStage = 0, readStages = 0;
    VkAccessFlags2 writeAccess = 0;
    VkPipelineStageFlags2 visibleTo = 0;  // stages that already saw the last write
    bool written = false;
};

// Culling, backwards: a pass runs if it has a side effect or writes a resource that a later
// running pass reads. (A resource may be written by several passes in turn.)
void cull(const std::vector<PassDecl>& passes, size_t nr, Plan& plan) {
    const size_t np = passes.size();
    std::vector<bool> needed(nr, false);
    for (size_t i = np; i-- > 0;) {
        const PassDecl& p = passes[i];
        bool live = p.sideEffect;
        for (const Access& a : p.accesses)
            if (isWrite(a.usage) && needed[size_t(a.resource)]) live = true;
        if (!live) continue;
        plan.culled[i] = false;
        // Earlier versions of what it writes are not needed by it; what it reads is.
        for (const Access& a : p.accesses)
            if (isWrite(a.usage)) needed[size_t(a.resource)] = false;
        for (const Access& a : p.accesses)
            if (!isWrite(a.usage)) needed[size_t(a.resource)] = true;
    }
    for (size_t i = 0; i < np; ++i)
        if (!plan.culled[i]) plan.order.push_back(int(i));
}

// The barrier one access needs (if any) given the resource's state, merged into the pass's list;
// then the state after the access.
void recordAccess(const PassDecl& p, int pi, const Access& a, const ResourceDecl& res, State& s, Plan& plan) {
    bool write = isWrite(a.usage);
    if (!write && !s.written) throw Error("graph", fmt::format("pass '{}' reads '{}' before any pass writes it", p.name, res.name));
    VkImageLayout layout = layoutFor(a.usage, res.format);
    VkPipelineStageFlags2 stage = stageFor(a.usage, p.kind, res.format);
    VkAccessFlags2 access = accessFor(a.usage);
    // A first write starts from UNDEFINED (nothing to keep); later ones keep the content.
    Barrier b{a.resource, 0, stage, 0, access, s.layout, layout};
    bool needBarrier = false;
    if (s.layout != layout) {
        needBarrier = true;
        b.srcStage = s.writeStage | s.readStages;
        b.srcAccess = s.writeAccess;
    } else if (write) {
        if (s.writeStage || s.readStages) {
            needBarrier = true;
            b.srcStage = s.writeStage | s.readStages;
            b.srcAccess = s.writeAccess;
        }
    } else if ((s.visibleTo & stage) != stage) {
        needBarrier = true;
        b.srcStage = s.writeStage;
        b.srcAccess = s.writeAccess;
    }
    if (!s.written && !res.imported) b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    if (needBarrier) {
        if (b.srcStage == 0) b.srcStage = VK_PIPELINE_STAGE_2_NONE;
        // Merge with a barrier on the same resource in this pass (e.g. read+write access).
        auto& list = plan.barriers[size_t(pi)];
        auto it = std::find_if(list.begin(), list.end(), [&](const Barrier& x) { return x.resource == a.resource; });
        if (it != list.end()) {
            if (it->newLayout != layout) throw Error("graph", fmt::format("pass '{}' uses '{}' in two layouts", p.name, res.name));
            it->dstStage |= stage;
            it->dstAccess |= access;
        } else {
            list.push_back(b);
        }
    }
    s.layout = layout;
    if (write) {
        s.written = true;
        s.writeStage = stage;
        s.writeAccess = access & (VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
        s.readStages = 0;
        s.visibleTo = 0;
    } else {
        s.readStages |= stage;
        s.visibleTo |= stage;
    }
}

// Barriers in execution order: each access against the state its resource is in.
void deriveBarriers(const std::vector<ResourceDecl>& resources, const std::vector<PassDecl>& passes, Plan& plan) {
    const size_t nr = resources.size();
    std::vector<State> st(nr);
    for (size_t r = 0; r < nr; ++r)
        if (resources[r].imported) {
            st[r].layout = resources[r].importedLayout;
            st[r].written = true;  // its content comes from outside
            st[r].writeStage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
            st[r].writeAccess = VK_ACCESS_2_MEMORY_WRITE_BIT;
        }

    for (size_t pos = 0; pos < plan.order.size(); ++pos) {
        int pi = plan.order[pos];
        const PassDecl& p = passes[size_t(pi)];
        for (const Access& a : p.accesses) {
            size_t r = size_t(a.resource);
            plan.imageUsage[r] |= imageUsageFor(a.usage);
            if (plan.firstUse[r] < 0) plan.firstUse[r] = int(pos);
            plan.lastUse[r] = int(pos);
            recordAccess(p, pi, a, resources[r], st[r], plan);
        }
    }
}

// Aliasing: transient images whose lifetimes [first, last] don't overlap share a memory slot.
// Returns the transient images in order of first use.
std::vector<int> assignSlots(const std::vector<ResourceDecl>& resources, bool alias, Plan& plan) {
    const size_t nr = resources.size();
    // Greedy in order of first use; a slot is free once its last occupant's last use is past.
    std::vector<int> byFirst;
    for (size_t r = 0; r < nr; ++r) {
        if (resources[r].imported || plan.firstUse[r] < 0) continue;
        byFirst.push_back(int(r));
        plan.transientBytesWithoutAliasing += resources[r].bytes();
    }
    std::stable_sort(byFirst.begin(), byFirst.end(), [&](int a, int b) { return plan.firstUse[size_t(a)] < plan.firstUse[size_t(b)]; });
    // Any kinds of image may share memory (the first use after a takeover starts from UNDEFINED);
    // the allocator gives a slot's members separate memory if their memory types don't meet.
    // Best fit: the free slot whose size is closest to the newcomer's, so small images don't
    // grow the big slots.
    struct Slot {
        int lastUse;
        uint64_t bytes;
    };
    std::vector<Slot> slots;
    for (int r : byFirst) {
        const ResourceDecl& res = resources[size_t(r)];
        int chosen = -1;
        if (alias) {
            uint64_t bestCost = UINT64_MAX;
            for (size_t s = 0; s < slots.size(); ++s) {
                if (slots[s].lastUse >= plan.firstUse[size_t(r)]) continue;
                uint64_t grow = res.bytes() > slots[s].bytes ? res.bytes() - slots[s].bytes : 0;
                uint64_t waste = slots[s].bytes > res.bytes() ? slots[s].bytes - res.bytes() : 0;
                uint64_t cost = grow * 4 + waste;  // growing memory costs more than leaving some unused
                if (cost < bestCost) {
                    bestCost = cost;
                    chosen = int(s);
                }
            }
        }
        if (chosen < 0) {
            slots.push_back({-1, 0});
            chosen = int(slots.size() - 1);
        }
        slots[size_t(chosen)].lastUse = plan.lastUse[size_t(r)];
        slots[size_t(chosen)].bytes = std::max(slots[size_t(chosen)].bytes, res.bytes());
        plan.aliasSlot[size_t(r)] = chosen;
    }
    plan.slotCount = int(slots.size());
    for (const Slot& s : slots) plan.transientBytes += s.bytes;
    return byFirst;
}

// A resource that takes over a slot must wait for its predecessor's last use: make the first
// barrier of the newcomer depend on everything (conservative and rare).
void orderTakeovers(const std::vector<int>& byFirst, Plan& plan) {
    for (int r : byFirst) {
        int slot = plan.aliasSlot[size_t(r)];
        bool hasPredecessor = false;
        for (int q : byFirst)
            if (q != r && plan.aliasSlot[size_t(q)] == slot && plan.lastUse[size_t(q)] < plan.firstUse[size_t(r)]) hasPredecessor = true;
        if (!hasPredecessor) continue;
        int pi = plan.order[size_t(plan.firstUse[size_t(r)])];
        for (Barrier& b : plan.barriers[size_t(pi)])
            if (b.resource == r) {
                b.srcStage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
                b.srcAccess = VK_ACCESS_2_MEMORY_WRITE_BIT;
            }
    }
}

}  // namespace

Plan compilePlan(const std::vector<ResourceDecl>& resources, const std::vector<PassDecl>& passes, bool alias) {
    const size_t nr = resources.size(), np = passes.size();
    Plan plan;
    plan.culled.assign(np, true);
    plan.barriers.assign(np, {});
    plan.imageUsage.assign(nr, 0);
    plan.firstUse.assign(nr, -1);
    plan.lastUse.assign(nr, -1);
    plan.aliasSlot.assign(nr, -1);
    for (const PassDecl& p : passes)
        for (const Access& a : p.accesses)
            if (a.resource < 0 || size_t(a.resource) >= nr)
                throw Error("graph", fmt::format("pass '{}' uses an unknown resource id {}", p.name, a.resource));
    cull(passes, nr, plan);
    deriveBarriers(resources, passes, plan);
    orderTakeovers(assignSlots(resources, alias, plan), plan);
    return plan;
}

std::string planToText(const std::vector<ResourceDecl>& res, const std::vector<PassDecl>& passes, const Plan& plan) {
    std::string s = "render graph\n";
    for (size_t i = 0; i < passes.size(); ++i) {
        const PassDecl& p = passes[i];
        s += fmt::format("  pass {}{}\n", p.name, plan.culled[i] ? "  (culled)" : "");
        for (const Barrier& b : plan.barriers[i])
            s += fmt::format("    barrier {}: layout {} -> {}\n", res[size_t(b.resource)].name, int(b.oldLayout), int(b.newLayout));
        for (const Access& a : p.accesses)
            s += fmt::format("    {} {} ({})\n", isWrite(a.usage) ? "writes" : "reads ", res[size_t(a.resource)].name, usageName(a.usage));
    }
    s += "resources\n";
    for (size_t r = 0; r < res.size(); ++r) {
        if (plan.firstUse[r] < 0) continue;
        s += fmt::format("  {} {}x{} fmt={} samples={} {} life=[{},{}] slot={}\n", res[r].name, res[r].width, res[r].height,
                         int(res[r].format), int(res[r].samples), res[r].imported ? "imported" : "transient", plan.firstUse[r],
                         plan.lastUse[r], plan.aliasSlot[r]);
    }
    s += fmt::format("transient memory: {:.2f} MiB aliased, {:.2f} MiB without aliasing\n", plan.transientBytes / 1048576.0,
                     plan.transientBytesWithoutAliasing / 1048576.0);
    return s;
}

std::string planToDot(const std::vector<ResourceDecl>& res, const std::vector<PassDecl>& passes, const Plan& plan) {
    std::string s = "digraph render_graph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
    for (size_t r = 0; r < res.size(); ++r)
        if (plan.firstUse[r] >= 0)
            s += fmt::format("  r{} [shape=ellipse, label=\"{}\\n{}x{}\"{}];\n", r, res[r].name, res[r].width, res[r].height,
                             res[r].imported ? ", style=dashed" : "");
    for (size_t i = 0; i < passes.size(); ++i) {
        s += fmt::format("  p{} [shape=box, style=filled, fillcolor=\"{}\", label=\"{}\"];\n", i, plan.culled[i] ? "gray80" : "lightblue",
                         passes[i].name);
        for (const Access& a : passes[i].accesses) {
            if (isWrite(a.usage)) s += fmt::format("  p{} -> r{};\n", i, a.resource);
            else s += fmt::format("  r{} -> p{};\n", a.resource, i);
        }
    }
    return s + "}\n";
}

}  // namespace afterglow::graph
