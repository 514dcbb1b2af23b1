// Keeps the C library from handing llvmpipe's per-draw buffers back to the kernel: a large draw's time should not depend on the heap's history.
#pragma once

#include <string_view>

namespace glserve {

// llvmpipe allocates and frees its vertex buffers on every draw (about 3 MB
// for 35,000 vertices). glibc's malloc serves blocks past its mmap threshold
// with fresh mappings and trims the heap's top past its trim threshold; both
// thresholds move with what the process freed before, so the same draw either
// reuses warm memory or faults in and zeroes new pages on every frame. On this
// machine the bunny at full detail drew in 11 ms or 33 ms by that alone
// (bench/results/heap.md measures the settings). Fixing both thresholds high keeps the memory.
// Call once at the start of main(), before threads; a no-op where malloc is not glibc's.
// Returns whether the settings took.
bool keepFreedHeapMemory();

// Whether `part` ("keep": keepFreedHeapMemory at start; "trim": the server's
// malloc_trim every 5 s) is on: both unless GLSERVE_HEAP_TUNING lists others
// ("keep", "trim", "keep,trim", "none"). A knob for bench/heap.sh, which
// measures each against the others.
bool heapTuningEnabled(std::string_view part);

}  // namespace glserve
