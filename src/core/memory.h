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

}  // namespace afterglow
