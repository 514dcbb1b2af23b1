// PNG row filters (None, Sub, Up, Average, Paeth), their bit cost, row packing; AVX2 and scalar.
#include "png_filters.h"

#include <immintrin.h>

#include <cstdlib>
#include <cstring>

#include "png_checksum.h"

namespace glserve {
namespace {

std::uint8_t paethPredict(int a, int b, int c) {
    const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
    return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

void filterRowScalar(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp,
                     std::uint8_t* const out[kPngFilterTypes]) {
    const std::ptrdiff_t b = bpp;
    for (std::size_t i = 0; i < length; ++i) {
        const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i);
        const int x = row[j], a = row[j - b], up = prior[j], c = prior[j - b];
        out[0][i] = static_cast<std::uint8_t>(x);
        out[1][i] = static_cast<std::uint8_t>(x - a);
        out[2][i] = static_cast<std::uint8_t>(x - up);
        out[3][i] = static_cast<std::uint8_t>(x - ((a + up) >> 1));
        out[4][i] = static_cast<std::uint8_t>(x - paethPredict(a, up, c));
    }
}

__attribute__((target("avx2"))) __m256i load(const std::uint8_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}
__attribute__((target("avx2"))) void store(std::uint8_t* p, __m256i v) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
}

// Paeth on 16 pixels bytes widened to 16 bits: pa = |b - c|, pb = |a - c|,
// pc = |(b - c) + (a - c)|, first of a, b, c with the smallest distance.
__attribute__((target("avx2"))) __m256i paeth16(__m256i a, __m256i b, __m256i c) {
    const __m256i bc = _mm256_sub_epi16(b, c), ac = _mm256_sub_epi16(a, c);
    const __m256i pa = _mm256_abs_epi16(bc), pb = _mm256_abs_epi16(ac), pc = _mm256_abs_epi16(_mm256_add_epi16(bc, ac));
    const __m256i notA = _mm256_or_si256(_mm256_cmpgt_epi16(pa, pb), _mm256_cmpgt_epi16(pa, pc));
    const __m256i notB = _mm256_cmpgt_epi16(pb, pc);
    return _mm256_blendv_epi8(a, _mm256_blendv_epi8(b, c, notB), notA);
}

__attribute__((target("avx2"))) __m256i widen(const std::uint8_t* p) {
    return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

__attribute__((target("avx2"))) __m256i paeth32(const std::uint8_t* row, const std::uint8_t* prior, std::ptrdiff_t bpp) {
    const __m256i lo = paeth16(widen(row - bpp), widen(prior), widen(prior - bpp));
    const __m256i hi = paeth16(widen(row + 16 - bpp), widen(prior + 16), widen(prior + 16 - bpp));
    // packus works per 128-bit lane: put the quarters back in order.
    return _mm256_permute4x64_epi64(_mm256_packus_epi16(lo, hi), 0xD8);
}

__attribute__((target("avx2"))) void filterRowAvx2(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length,
                                                   int bpp, std::uint8_t* const out[kPngFilterTypes]) {
    const std::ptrdiff_t b = bpp;
    const __m256i one = _mm256_set1_epi8(1);
    for (std::size_t i = 0; i < length; i += 32) {
        const __m256i x = load(row + i), a = load(row + i - b), up = load(prior + i);
        // floor((a + up) / 2): avg rounds up, so take back the odd bit.
        const __m256i avg = _mm256_sub_epi8(_mm256_avg_epu8(a, up), _mm256_and_si256(_mm256_xor_si256(a, up), one));
        store(out[0] + i, x);
        store(out[1] + i, _mm256_sub_epi8(x, a));
        store(out[2] + i, _mm256_sub_epi8(x, up));
        store(out[3] + i, _mm256_sub_epi8(x, avg));
        store(out[4] + i, _mm256_sub_epi8(x, paeth32(row + i, prior + i, b)));
    }
}

std::uint64_t residualCostScalar(const std::uint8_t* r, std::size_t length, const FilterCost& cost) {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < length; ++i) sum += cost.byte[r[i]];
    return sum;
}

// Three nibble lookups, one blend each: bytes 0..15 by the low nibble from
// `low`, 240..255 from `high`, the rest by the high nibble from `group`.
__attribute__((target("avx2"))) std::uint64_t residualCostAvx2(const std::uint8_t* r, std::size_t length, const FilterCost& cost) {
    const __m256i low = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cost.low.data())));
    const __m256i high = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cost.high.data())));
    const __m256i group = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cost.group.data())));
    const __m256i nibble = _mm256_set1_epi8(0x0f), top = _mm256_set1_epi8(static_cast<char>(0xf0)), zero = _mm256_setzero_si256();
    __m256i sum = zero;
    std::size_t i = 0;
    for (; i + 32 <= length; i += 32) {
        const __m256i v = load(r + i);
        const __m256i lowNibble = _mm256_and_si256(v, nibble), highBits = _mm256_and_si256(v, top);
        const __m256i highNibble = _mm256_and_si256(_mm256_srli_epi16(v, 4), nibble);
        __m256i bits = _mm256_shuffle_epi8(group, highNibble);
        bits = _mm256_blendv_epi8(bits, _mm256_shuffle_epi8(low, lowNibble), _mm256_cmpeq_epi8(highBits, zero));
        bits = _mm256_blendv_epi8(bits, _mm256_shuffle_epi8(high, lowNibble), _mm256_cmpeq_epi8(highBits, top));
        sum = _mm256_add_epi64(sum, _mm256_sad_epu8(bits, zero));
    }
    const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(sum), _mm256_extracti128_si256(sum, 1));
    const std::uint64_t vectorSum = static_cast<std::uint64_t>(_mm_cvtsi128_si64(s)) + static_cast<std::uint64_t>(_mm_extract_epi64(s, 1));
    return vectorSum + residualCostScalar(r + i, length - i, cost);
}

void nonzeroMaskScalar(const std::uint8_t* data, std::size_t size, std::uint64_t* mask) {
    const std::size_t words = size / 64 + 1;
    std::memset(mask, 0, words * sizeof *mask);
    for (std::size_t i = 0; i < size; ++i) mask[i / 64] |= std::uint64_t{data[i] != 0} << (i % 64);
    mask[size / 64] |= ~std::uint64_t{0} << (size % 64);
}

__attribute__((target("avx2"))) void nonzeroMaskAvx2(const std::uint8_t* data, std::size_t size, std::uint64_t* mask) {
    const __m256i zero = _mm256_setzero_si256();
    std::size_t i = 0;
    for (; i + 64 <= size; i += 64) {
        const auto lo = static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(load(data + i), zero)));
        const auto hi = static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(load(data + i + 32), zero)));
        mask[i / 64] = ~(std::uint64_t{hi} << 32 | lo);
    }
    std::uint64_t last = ~std::uint64_t{0} << (size - i);
    for (std::size_t k = i; k < size; ++k) last |= std::uint64_t{data[k] != 0} << (k - i);
    mask[i / 64] = last;
}

void packRowScalar(const std::uint8_t* src, int width, int srcChannels, int dstChannels, std::uint8_t* dst) {
    if (srcChannels == dstChannels) {
        std::memcpy(dst, src, static_cast<std::size_t>(width) * static_cast<std::size_t>(srcChannels));
        return;
    }
    for (int x = 0; x < width; ++x)
        for (int c = 0; c < dstChannels; ++c) dst[dstChannels * x + c] = src[srcChannels * x + c];
}

// RGBA -> RGB, 8 pixels a step: drop every 4th byte within each 128-bit
// lane, then close the 4-byte gap between the lanes. Writes 32 bytes per 24.
__attribute__((target("avx2"))) void dropAlphaAvx2(const std::uint8_t* src, int width, std::uint8_t* dst) {
    const __m256i shuffle = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,
                                             0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    const __m256i order = _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7);
    int x = 0;
    for (; x + 8 <= width; x += 8)
        store(dst + 3 * x, _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(load(src + 4 * x), shuffle), order));
    packRowScalar(src + 4 * x, width - x, 4, 3, dst + 3 * x);
}

__attribute__((target("avx2"))) bool alphaIsOpaqueAvx2(const std::uint8_t* rgba, std::size_t pixels) {
    const __m256i alpha = _mm256_set1_epi32(static_cast<int>(0xff000000u));
    __m256i all = alpha;
    std::size_t i = 0;
    for (; i + 8 <= pixels; i += 8) all = _mm256_and_si256(all, load(rgba + 4 * i));
    if (!_mm256_testc_si256(all, alpha)) return false;
    for (; i < pixels; ++i)
        if (rgba[4 * i + 3] != 255) return false;
    return true;
}

}  // namespace

void filterRow(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp,
               std::uint8_t* const out[kPngFilterTypes], bool simd) {
    if (simd && cpuHasAvx2()) filterRowAvx2(row, prior, length, bpp, out);
    else filterRowScalar(row, prior, length, bpp, out);
}

std::uint64_t residualCost(const std::uint8_t* residuals, std::size_t length, const FilterCost& cost, bool simd) {
    return simd && cpuHasAvx2() ? residualCostAvx2(residuals, length, cost) : residualCostScalar(residuals, length, cost);
}

void nonzeroMask(const std::uint8_t* data, std::size_t size, std::uint64_t* mask, bool simd) {
    if (simd && cpuHasAvx2()) nonzeroMaskAvx2(data, size, mask);
    else nonzeroMaskScalar(data, size, mask);
}

void packRow(const std::uint8_t* src, int width, int srcChannels, int dstChannels, std::uint8_t* dst, bool simd) {
    if (simd && srcChannels == 4 && dstChannels == 3 && cpuHasAvx2()) dropAlphaAvx2(src, width, dst);
    else packRowScalar(src, width, srcChannels, dstChannels, dst);
}

bool alphaIsOpaque(const std::uint8_t* rgba, std::size_t pixels, bool simd) {
    if (simd && cpuHasAvx2()) return alphaIsOpaqueAvx2(rgba, pixels);
    std::uint8_t all = 255;
    for (std::size_t i = 0; i < pixels; ++i) all &= rgba[4 * i + 3];
    return all == 255;
}

}  // namespace glserve
