#pragma once
// What this process holds in host memory, for soak checks (bench, the viewer's "memory" event).
#include <cstdint>

namespace afterglow {

// Resident set size now (not the peak), from /proc/self/statm.
uint64_t currentRssBytes();
// Peak resident set size so far.
uint64_t peakRssBytes();
// Bytes the allocator has handed out and not had back (mallinfo2, every arena; in ASan builds,
// ASan's own count): unlike RSS, not moved by pages the allocator keeps or returns, so it shows a
// leak of a few bytes per frame.
uint64_t heapInUseBytes();

// What afterglow's own code holds through operator new (core/owned_heap.cpp says how it is told
// apart from the driver's and other libraries' allocations, which share the heap): the measure
// for leak checks, since the process heap moves by tens of MiB with the driver's work.
struct OwnedHeap {
    uint64_t bytes = 0, blocks = 0;
};
OwnedHeap ownedHeap();
bool ownedHeapCounted();  // false in sanitizer builds (ASan keeps its own operator new)

// From now on operator new fails (std::bad_alloc) once this process holds `bytes` more through it
// than now, whoever allocates: for a child process that must not outgrow its share
// (asset/assimp_import.cpp), where RLIMIT_DATA alone lets it reuse the free heap it inherited.
// No effect in sanitizer builds.
void limitHeapGrowth(uint64_t bytes);

}  // namespace afterglow
