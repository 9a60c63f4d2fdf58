// The owned-heap count (core/memory.h): afterglow's own operator new allocations are counted and
// given back when freed; malloc, which the C libraries (the Vulkan driver among them) use, is not.
#include "core/memory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

using namespace afterglow;

TEST(OwnedHeap, CountsOwnAllocationsUntilFreedAndNotMalloc) {
    if (!ownedHeapCounted()) GTEST_SKIP() << "not counted in sanitizer builds";
    OwnedHeap before = ownedHeap();
    auto block = std::make_unique<std::vector<char>>(1 << 20);
    OwnedHeap during = ownedHeap();
    EXPECT_GE(during.bytes - before.bytes, uint64_t(1 << 20));
    EXPECT_GE(during.blocks - before.blocks, 2u) << "the vector object and its storage";
    block.reset();
    EXPECT_EQ(ownedHeap().bytes, before.bytes) << "freed blocks are given back exactly";
    void* c = std::malloc(1 << 20);
    EXPECT_LT(ownedHeap().bytes - before.bytes, uint64_t(1 << 16)) << "malloc is not operator new";
    std::free(c);
    void* raw = ::operator new(32768);  // a call, not a new-expression: the compiler may not elide it
    EXPECT_GE(ownedHeap().bytes - before.bytes, 32768u);
    ::operator delete(raw);
    EXPECT_EQ(ownedHeap().bytes, before.bytes);
}
