#include "core/memory.h"

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

#include "core/sanitizer.h"

#if AFTERGLOW_ASAN
// In the sanitizer runtime (GCC's and Clang's); GCC 12 ships no header declaring it.
extern "C" size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace afterglow {

uint64_t currentRssBytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long pages = 0, resident = 0;
    int n = std::fscanf(f, "%lu %lu", &pages, &resident);
    std::fclose(f);
    return n == 2 ? uint64_t(resident) * uint64_t(sysconf(_SC_PAGESIZE)) : 0;
}

uint64_t peakRssBytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return uint64_t(u.ru_maxrss) * 1024;
}

uint64_t heapInUseBytes() {
#if AFTERGLOW_ASAN
    // ASan's allocator replaces glibc's (mallinfo2 then reports zeros); it counts what it has
    // handed out and not had back, quarantine excluded.
    return uint64_t(__sanitizer_get_current_allocated_bytes());
#else
    struct mallinfo2 m = mallinfo2();
    return uint64_t(m.uordblks) + uint64_t(m.hblkhd);
#endif
}

}  // namespace afterglow
