// Counts the bytes that afterglow's own code holds through operator new, so that soak checks
// judge what afterglow owns instead of the whole process heap, which the Vulkan driver shares
// (lavapipe's LLVM JIT and its worker threads hold blocks of tens of MiB for a while, more so
// on a loaded machine: that made heap-based checks flaky).
//
// How: the global operator new and delete are replaced. Each block gets a 16-byte header with its
// size and whether the caller's return address lies in the executable's own text (afterglow's
// code, the statically linked shaderc/glslang, and every template instantiated there: std
// containers, std::function, smart pointers). Allocations from shared libraries (the driver,
// the validation layer, libstdc++'s out-of-line std::string code) are not counted. Aligned new
// is left to the library's default (it pairs with the library's aligned delete).
//
// Not in sanitizer builds: ASan's own operator new must stay (its new/delete mismatch checks).
#include "core/memory.h"
#include "core/sanitizer.h"

#if !AFTERGLOW_ASAN
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

extern "C" char __executable_start;  // GNU ld: start of the executable's first segment
extern "C" char etext;               // GNU ld: end of its text

namespace {

std::atomic<int64_t> gOwnedBytes{0};
std::atomic<int64_t> gOwnedBlocks{0};
// limitHeapGrowth: while on, the bytes operator new may still hand out, whoever asks.
std::atomic<bool> gLimited{false};
std::atomic<int64_t> gGrowthLeft{0};

struct alignas(16) Header {
    uint64_t size;
    uint64_t owned;  // kOwned or kForeign: anything else is not our block
};
constexpr uint64_t kOwned = 0xa11c0ffee0000001ull, kForeign = 0xa11c0ffee0000000ull;

bool inExecutable(const void* ra) {
    auto p = static_cast<const char*>(ra);
    return p >= &__executable_start && p < &etext;
}

void* allocate(std::size_t n, const void* caller, bool nothrow) {
    bool overBudget = gLimited.load(std::memory_order_relaxed) && gGrowthLeft.fetch_sub(int64_t(n)) < int64_t(n);
    if (overBudget) gGrowthLeft.fetch_add(int64_t(n));
    void* raw = overBudget ? nullptr : std::malloc(sizeof(Header) + (n ? n : 1));
    if (!raw) {
        if (nothrow) return nullptr;
        throw std::bad_alloc();
    }
    auto* h = static_cast<Header*>(raw);
    h->size = n;
    h->owned = inExecutable(caller) ? kOwned : kForeign;
    if (h->owned == kOwned) {
        gOwnedBytes.fetch_add(int64_t(n), std::memory_order_relaxed);
        gOwnedBlocks.fetch_add(1, std::memory_order_relaxed);
    }
    return h + 1;
}

void release(void* p) noexcept {
    if (!p) return;
    Header* h = static_cast<Header*>(p) - 1;
    if (gLimited.load(std::memory_order_relaxed)) gGrowthLeft.fetch_add(int64_t(h->size));
    if (h->owned == kOwned) {
        gOwnedBytes.fetch_sub(int64_t(h->size), std::memory_order_relaxed);
        gOwnedBlocks.fetch_sub(1, std::memory_order_relaxed);
    }
    h->owned = 0;  // a second delete of the same block no longer looks like ours
    std::free(h);
}

}  // namespace

// __builtin_return_address(0) is the caller's address: these must not be inlined into it, and
// they are not (a replaced operator new is called through the PLT or directly, never inlined).
void* operator new(std::size_t n) { return allocate(n, __builtin_return_address(0), false); }
void* operator new[](std::size_t n) { return allocate(n, __builtin_return_address(0), false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, __builtin_return_address(0), true); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, __builtin_return_address(0), true); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace afterglow {
bool ownedHeapCounted() { return true; }
OwnedHeap ownedHeap() { return {uint64_t(gOwnedBytes.load()), uint64_t(gOwnedBlocks.load())}; }
void limitHeapGrowth(uint64_t bytes) {
    gGrowthLeft.store(int64_t(std::min<uint64_t>(bytes, uint64_t(INT64_MAX) / 2)));
    gLimited.store(true);
}
}  // namespace afterglow

#else

namespace afterglow {
bool ownedHeapCounted() { return false; }
OwnedHeap ownedHeap() { return {}; }
void limitHeapGrowth(uint64_t) {}
}  // namespace afterglow

#endif
