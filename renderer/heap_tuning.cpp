#include "heap_tuning.h"

#include <cstdlib>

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

bool heapTuningEnabled(std::string_view part) {
    const char* setting = std::getenv("GLSERVE_HEAP_TUNING");
    if (!setting || !*setting) return true;
    for (std::string_view rest = setting; !rest.empty();) {
        const std::size_t comma = rest.find(',');
        if (rest.substr(0, comma) == part) return true;
        rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    return false;
}

}  // namespace glserve
