#include "heap_tuning.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace glserve {

bool keepFreedHeapMemory() {
#if defined(__GLIBC__)
    // 32 MiB is the largest mmap threshold glibc accepts on 64-bit; above it a
    // block is rare enough (a texture's upload) to map fresh.
    constexpr int kMmapThreshold = 32 << 20;
    constexpr int kTrimThreshold = 512 << 20;
    return mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 && mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
#else
    return false;
#endif
}

}  // namespace glserve
