// Graph compilation on mock pass lists, no GPU: culling, barrier derivation, aliasing.
#include "graph/plan.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace afterglow;
using namespace afterglow::graph;

namespace {

ResourceDecl image(const std::string& name, uint32_t w = 64, uint32_t h = 64, VkFormat f = VK_FORMAT_R16G16B16A16_SFLOAT) {
    ResourceDecl d;
    d.name = name;
    d.width = w;
    d.height = h;
    d.format = f;
    return d;
}

const Barrier* barrierFor(const Plan& p, int pass, ResourceId r) {
    for (const Barrier& b : p.barriers[size_t(pass)])
        if (b.resource == r) return &b;
    return nullptr;
}

}  // namespace

TEST(GraphPlan, ComputeChainBarriers) {
    // 0: A writes X (storage); 1: B reads X, writes Y; 2: readback copies Y.
    std::vector<ResourceDecl> res = {image("X"), image("Y")};
    std::vector<PassDecl> passes = {
        {"A", PassKind::Compute, {{0, Usage::StorageWrite}}},
        {"B", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}},
        {"readback", PassKind::Transfer, {{1, Usage::TransferSrc}}, true},
    };
    Plan p = compilePlan(res, passes);
    ASSERT_EQ(p.order, (std::vector<int>{0, 1, 2}));

    const Barrier* first = barrierFor(p, 0, 0);
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(first->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED) << "first write discards";
    EXPECT_EQ(first->newLayout, VK_IMAGE_LAYOUT_GENERAL);

    const Barrier* raw = barrierFor(p, 1, 0);
    ASSERT_NE(raw, nullptr);
    EXPECT_EQ(raw->oldLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(raw->newLayout, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    EXPECT_EQ(raw->srcStage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(raw->srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(raw->dstStage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(raw->dstAccess, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);

    const Barrier* copy = barrierFor(p, 2, 1);
    ASSERT_NE(copy, nullptr);
    EXPECT_EQ(copy->newLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(copy->dstAccess, VK_ACCESS_2_TRANSFER_READ_BIT);
    EXPECT_EQ(p.imageUsage[1], VkImageUsageFlags(VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT));
}

TEST(GraphPlan, RasterToComputeBarriers) {
    std::vector<ResourceDecl> res = {image("color", 64, 64, VK_FORMAT_R8G8B8A8_UNORM), image("depth", 64, 64, VK_FORMAT_D32_SFLOAT),
                                     image("out")};
    std::vector<PassDecl> passes = {
        {"gbuffer", PassKind::Graphics, {{0, Usage::ColorAttachment}, {1, Usage::DepthAttachment}}},
        {"light", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::Sampled}, {2, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    const Barrier* d = barrierFor(p, 1, 1);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->srcStage, VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT);
    EXPECT_EQ(d->srcAccess, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    EXPECT_EQ(d->oldLayout, VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(d->newLayout, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    const Barrier* c = barrierFor(p, 1, 0);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->srcStage, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    EXPECT_EQ(c->srcAccess, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
}

TEST(GraphPlan, SecondReaderInSameStageNeedsNoBarrier) {
    std::vector<ResourceDecl> res = {image("X"), image("Y"), image("Z")};
    std::vector<PassDecl> passes = {
        {"w", PassKind::Compute, {{0, Usage::StorageWrite}}},
        {"r1", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}, true},
        {"r2", PassKind::Compute, {{0, Usage::Sampled}, {2, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    EXPECT_NE(barrierFor(p, 1, 0), nullptr);
    EXPECT_EQ(barrierFor(p, 2, 0), nullptr) << "the write was already made visible to compute reads";
}

TEST(GraphPlan, WriteAfterReadWaitsForReaders) {
    // X written, read, then written again by a later pass (e.g. a history buffer).
    std::vector<ResourceDecl> res = {image("X"), image("Y")};
    std::vector<PassDecl> passes = {
        {"w1", PassKind::Compute, {{0, Usage::StorageWrite}}},
        {"r", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}, true},
        {"w2", PassKind::Compute, {{0, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    const Barrier* war = barrierFor(p, 2, 0);
    ASSERT_NE(war, nullptr);
    EXPECT_EQ(war->oldLayout, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL) << "content is kept on a later write";
    EXPECT_TRUE(war->srcStage & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
}

TEST(GraphPlan, CullsPassesWhoseOutputsNobodyReads) {
    std::vector<ResourceDecl> res = {image("X"), image("unused"), image("Y")};
    std::vector<PassDecl> passes = {
        {"a", PassKind::Compute, {{0, Usage::StorageWrite}}},
        {"dead", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}},
        {"b", PassKind::Compute, {{0, Usage::Sampled}, {2, Usage::StorageWrite}}},
        {"out", PassKind::Transfer, {{2, Usage::TransferSrc}}, true},
    };
    Plan p = compilePlan(res, passes);
    EXPECT_EQ(p.order, (std::vector<int>{0, 2, 3}));
    EXPECT_TRUE(p.culled[1]);
    EXPECT_EQ(p.firstUse[1], -1) << "a culled pass's resources are never allocated";
    EXPECT_EQ(p.aliasSlot[1], -1);
}

TEST(GraphPlan, AliasesTransientsWithDisjointLifetimes) {
    // X: [0,1], Y: [1,2], Z: [2,3]: X and Z may share memory, Y overlaps both.
    std::vector<ResourceDecl> res = {image("X"), image("Y"), image("Z"), image("W")};
    std::vector<PassDecl> passes = {
        {"p0", PassKind::Compute, {{0, Usage::StorageWrite}}},
        {"p1", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}},
        {"p2", PassKind::Compute, {{1, Usage::Sampled}, {2, Usage::StorageWrite}}},
        {"p3", PassKind::Compute, {{2, Usage::Sampled}, {3, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    EXPECT_EQ(p.aliasSlot[0], p.aliasSlot[2]);
    EXPECT_NE(p.aliasSlot[0], p.aliasSlot[1]);
    EXPECT_EQ(p.aliasSlot[1], p.aliasSlot[3]);
    EXPECT_EQ(p.slotCount, 2);
    EXPECT_EQ(p.transientBytes, 2 * res[0].bytes());
    EXPECT_EQ(p.transientBytesWithoutAliasing, 4 * res[0].bytes());
    // Z takes over X's memory: its first barrier waits for everything before.
    const Barrier* b = barrierFor(p, 2, 2);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->srcStage, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);

    Plan noAlias = compilePlan(res, passes, false);
    EXPECT_EQ(noAlias.slotCount, 4);
}

TEST(GraphPlan, AliasesAcrossSampleCountsOnceDead) {
    std::vector<ResourceDecl> res = {image("ms"), image("X"), image("Y")};
    res[0].samples = VK_SAMPLE_COUNT_4_BIT;
    std::vector<PassDecl> passes = {
        {"p0", PassKind::Graphics, {{0, Usage::ColorAttachment}}},
        {"p1", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}},
        {"p2", PassKind::Compute, {{1, Usage::Sampled}, {2, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    EXPECT_EQ(p.aliasSlot[0], p.aliasSlot[2]) << "the MSAA image is dead after p1: its memory is reused";
    EXPECT_NE(p.aliasSlot[0], p.aliasSlot[1]);
}

TEST(GraphPlan, AliasingPrefersTheClosestSize) {
    // Two dead slots (big, small); a small newcomer takes the small one.
    std::vector<ResourceDecl> res = {image("big", 256, 256), image("small", 16, 16), image("gate"), image("newSmall", 16, 16),
                                     image("out")};
    std::vector<PassDecl> passes = {
        {"a", PassKind::Compute, {{0, Usage::StorageWrite}, {1, Usage::StorageWrite}}},
        {"b", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::Sampled}, {2, Usage::StorageWrite}}},
        {"c", PassKind::Compute, {{2, Usage::Sampled}, {3, Usage::StorageWrite}}},
        {"d", PassKind::Compute, {{3, Usage::Sampled}, {4, Usage::StorageWrite}}, true},
    };
    Plan p = compilePlan(res, passes);
    EXPECT_EQ(p.aliasSlot[3], p.aliasSlot[1]);
}

TEST(GraphPlan, ReadingUnwrittenResourceIsAnError) {
    std::vector<ResourceDecl> res = {image("X"), image("Y")};
    std::vector<PassDecl> passes = {{"r", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}, true}};
    try {
        compilePlan(res, passes);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("reads 'X' before any pass writes it"), std::string::npos) << e.what();
    }
}

TEST(GraphPlan, ImportedResourceStartsInItsLayout) {
    std::vector<ResourceDecl> res = {image("history"), image("out")};
    res[0].imported = true;
    res[0].importedLayout = VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL;
    std::vector<PassDecl> passes = {{"use", PassKind::Compute, {{0, Usage::Sampled}, {1, Usage::StorageWrite}}, true}};
    Plan p = compilePlan(res, passes);
    const Barrier* b = barrierFor(p, 0, 0);
    ASSERT_NE(b, nullptr) << "outside writes (e.g. last frame's) must be waited for";
    EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL) << "kept: no transition, content preserved";
    EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    EXPECT_EQ(p.aliasSlot[0], -1) << "imported resources are not the graph's to alias";
}

TEST(GraphPlan, PrintsTextAndDot) {
    std::vector<ResourceDecl> res = {image("X")};
    std::vector<PassDecl> passes = {{"only", PassKind::Compute, {{0, Usage::StorageWrite}}, true}};
    Plan p = compilePlan(res, passes);
    EXPECT_NE(planToText(res, passes, p).find("pass only"), std::string::npos);
    std::string dot = planToDot(res, passes, p);
    EXPECT_EQ(dot.rfind("digraph", 0), 0u);
    EXPECT_NE(dot.find("p0 -> r0"), std::string::npos);
}
