// Adler-32 (zlib stream) and CRC-32 (PNG chunks): scalar and SIMD, same results.
#pragma once

#include <cstddef>
#include <cstdint>

namespace glserve {

// Both follow zlib's crc32()/adler32() conventions: pass the previous result
// (0 for CRC-32, 1 for Adler-32 at the start) to continue a running checksum.
// simd selects the vector code when the CPU has it (AVX2 for Adler-32,
// PCLMULQDQ + SSE4.1 for CRC-32); the result never depends on it.
std::uint32_t adler32(std::uint32_t adler, const std::uint8_t* data, std::size_t size, bool simd);
std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size, bool simd);

// What this CPU can run (the dispatch is per call: no global switch).
bool cpuHasAvx2();
bool cpuHasClmul();

}  // namespace glserve
