// Adler-32 by AVX2 sums of weighted bytes, CRC-32 by carry-less multiply folding; table fallbacks.
#include "png_checksum.h"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cstring>

namespace glserve {
namespace {

constexpr std::uint32_t kAdlerMod = 65521;
// Largest n such that 255 n (n + 1) / 2 + (n + 1) (kAdlerMod - 1) fits 32 bits: zlib's NMAX.
constexpr std::size_t kAdlerChunk = 5552;

std::uint32_t adler32Scalar(std::uint32_t adler, const std::uint8_t* p, std::size_t n) {
    std::uint32_t a = adler & 0xffff, b = adler >> 16;
    while (n > 0) {
        const std::size_t k = std::min(n, kAdlerChunk);
        n -= k;
        for (std::size_t i = 0; i < k; ++i) {
            a += p[i];
            b += a;
        }
        p += k;
        a %= kAdlerMod;
        b %= kAdlerMod;
    }
    return b << 16 | a;
}

__attribute__((target("avx2"))) std::uint64_t sum64(__m256i v) {
    const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    return static_cast<std::uint64_t>(_mm_cvtsi128_si64(s)) + static_cast<std::uint64_t>(_mm_extract_epi64(s, 1));
}

// Per 32-byte block t of a chunk of k blocks, a grows by the block's sum S_t
// and b by 32 (k - 1 - t) S_t (the earlier blocks' sums, counted once per
// later block) plus the bytes weighted 32..1 within the block.
__attribute__((target("avx2"))) std::uint32_t adler32Avx2(std::uint32_t adler, const std::uint8_t* p, std::size_t n) {
    std::uint64_t a = adler & 0xffff, b = adler >> 16;
    const __m256i weights = _mm256_setr_epi8(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14,
                                             13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
    const __m256i ones = _mm256_set1_epi16(1), zero = _mm256_setzero_si256();
    constexpr std::size_t kChunk = kAdlerChunk / 32 * 32;
    while (n >= 32) {
        const std::size_t k = std::min(n, kChunk) / 32;
        __m256i sums = zero, prefix = zero, weighted = zero;
        for (std::size_t t = 0; t < k; ++t) {
            const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 32 * t));
            prefix = _mm256_add_epi64(prefix, sums);
            sums = _mm256_add_epi64(sums, _mm256_sad_epu8(v, zero));
            weighted = _mm256_add_epi32(weighted, _mm256_madd_epi16(_mm256_maddubs_epi16(v, weights), ones));
        }
        const __m256i w64 = _mm256_add_epi64(_mm256_cvtepu32_epi64(_mm256_castsi256_si128(weighted)),
                                             _mm256_cvtepu32_epi64(_mm256_extracti128_si256(weighted, 1)));
        b += 32 * k * a + 32 * sum64(prefix) + sum64(w64);
        a += sum64(sums);
        a %= kAdlerMod;
        b %= kAdlerMod;
        p += 32 * k;
        n -= 32 * k;
    }
    return adler32Scalar(static_cast<std::uint32_t>(b << 16 | a), p, n);
}

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
    std::array<std::uint32_t, 256> table{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        table[i] = c;
    }
    return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();

// The CRC register without zlib's pre- and post-inversion.
std::uint32_t crcRegister(std::uint32_t c, const std::uint8_t* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) c = kCrcTable[(c ^ p[i]) & 0xff] ^ (c >> 8);
    return c;
}

__attribute__((target("pclmul,sse4.1"))) __m128i fold(__m128i x, __m128i k, __m128i next) {
    return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), next);
}

__attribute__((target("pclmul,sse4.1"))) __m128i load128(const std::uint8_t* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
}

// Folding keeps four 128-bit lanes whose CRC equals the CRC of all the input
// so far: each step multiplies a lane by x^(512+-32) mod P (x^(128+-32) for
// the one-lane steps) and adds the next 16 bytes. The last 16-byte lane is
// then run through the table register from zero, which needs no Barrett step.
// Constants: the reflected powers of x modulo the CRC-32 polynomial, as in
// Intel's "Fast CRC Computation Using PCLMULQDQ" paper.
__attribute__((target("pclmul,sse4.1"))) std::uint32_t crc32Clmul(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
    if (n < 64) return ~crcRegister(~crc, p, n);
    const __m128i k512 = _mm_set_epi64x(0x1c6e41596, 0x154442bd4);
    const __m128i k128 = _mm_set_epi64x(0x0ccaa009e, 0x1751997d0);
    __m128i x0 = _mm_xor_si128(load128(p), _mm_cvtsi32_si128(static_cast<int>(~crc)));
    __m128i x1 = load128(p + 16), x2 = load128(p + 32), x3 = load128(p + 48);
    p += 64;
    n -= 64;
    for (; n >= 64; p += 64, n -= 64) {
        x0 = fold(x0, k512, load128(p));
        x1 = fold(x1, k512, load128(p + 16));
        x2 = fold(x2, k512, load128(p + 32));
        x3 = fold(x3, k512, load128(p + 48));
    }
    __m128i x = fold(fold(fold(x0, k128, x1), k128, x2), k128, x3);
    for (; n >= 16; p += 16, n -= 16) x = fold(x, k128, load128(p));
    std::uint8_t lane[16];
    _mm_storeu_si128(reinterpret_cast<__m128i*>(lane), x);
    return ~crcRegister(crcRegister(0, lane, 16), p, n);
}

// Slice-by-1 is enough for the fallback: CRC-32 only covers the compressed bytes.
std::uint32_t crc32Scalar(std::uint32_t crc, const std::uint8_t* p, std::size_t n) { return ~crcRegister(~crc, p, n); }

}  // namespace

bool cpuHasAvx2() { return __builtin_cpu_supports("avx2"); }
bool cpuHasClmul() { return __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1"); }

std::uint32_t adler32(std::uint32_t adler, const std::uint8_t* data, std::size_t size, bool simd) {
    return simd && cpuHasAvx2() ? adler32Avx2(adler, data, size) : adler32Scalar(adler, data, size);
}

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size, bool simd) {
    return simd && cpuHasClmul() ? crc32Clmul(crc, data, size) : crc32Scalar(crc, data, size);
}

}  // namespace glserve
