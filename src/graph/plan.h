#pragma once
// The render graph's compiler, as pure data: given resources and passes with their declared
// accesses, decide which passes run (culling), the barriers before each (synchronization2 stage,
// access and layout), each transient image's lifetime and which ones share memory (aliasing).
// No Vulkan device is needed, so this is unit-tested on mock pass lists.
#include <string>
#include <vector>

#include "gpu/vk.h"

namespace afterglow::graph {

using ResourceId = int;

enum class Usage {
    Sampled,          // read in a shader through a sampler / Texture2D
    StorageWrite,     // written in a shader as a storage image
    ColorAttachment,  // written by rasterisation
    DepthAttachment,  // depth test + write
    TransferSrc,      // copied from (readback)
    TransferDst,      // copied to
};

enum class PassKind { Compute, Graphics, Transfer };

struct Access {
    ResourceId resource;
    Usage usage;
};

// How a debug view shows an image. Auto decides by format: 8-bit as display values, depth and
// R32F as depth, RG16F as an octahedral normal, the rest as HDR colour.
enum class ViewAs { Auto, HdrColor, Display, Depth, Normal, Alpha, Velocity, Gray };  // Gray: R as a grey level

struct ResourceDecl {
    std::string name;
    ViewAs viewAs = ViewAs::Auto;  // declared by the pass that creates it
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t width = 0, height = 0, mips = 1;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    bool imported = false;                                     // owned outside the graph (history, swapchain, uploaded data)
    VkImageLayout importedLayout = VK_IMAGE_LAYOUT_UNDEFINED;  // layout it arrives in
    uint64_t bytes() const;                                    // size estimate for aliasing decisions and memory reports
};

struct PassDecl {
    std::string name;
    PassKind kind = PassKind::Compute;
    std::vector<Access> accesses;
    bool sideEffect = false;  // never culled (readback, present)
};

struct Barrier {
    ResourceId resource;
    VkPipelineStageFlags2 srcStage, dstStage;
    VkAccessFlags2 srcAccess, dstAccess;
    VkImageLayout oldLayout, newLayout;
};

struct Plan {
    std::vector<int> order;                      // indices of passes that run, in order
    std::vector<bool> culled;                    // per pass
    std::vector<std::vector<Barrier>> barriers;  // per pass (by pass index), recorded before it
    std::vector<VkImageUsageFlags> imageUsage;   // per resource: union of its usages
    std::vector<int> firstUse, lastUse;          // per resource: position in `order`, -1 = unused
    std::vector<int> aliasSlot;                  // per transient resource: memory slot, -1 = none
    int slotCount = 0;
    uint64_t transientBytes = 0;  // sum over slots of the largest member
    uint64_t transientBytesWithoutAliasing = 0;
};

// Throws Error("graph", ...) when a pass reads a resource nobody wrote and that is not imported.
Plan compilePlan(const std::vector<ResourceDecl>& resources, const std::vector<PassDecl>& passes, bool alias = true);

VkImageLayout layoutFor(Usage u, VkFormat format);
VkAccessFlags2 accessFor(Usage u);
VkPipelineStageFlags2 stageFor(Usage u, PassKind kind, VkFormat format);
bool isWrite(Usage u);
const char* usageName(Usage u);

// Text and Graphviz dot listings of a compiled graph.
std::string planToText(const std::vector<ResourceDecl>& resources, const std::vector<PassDecl>& passes, const Plan& plan);
std::string planToDot(const std::vector<ResourceDecl>& resources, const std::vector<PassDecl>& passes, const Plan& plan);

}  // namespace afterglow::graph
