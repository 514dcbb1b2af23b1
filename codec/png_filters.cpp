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

std::uint64_t residualCostScalar(const std::uint8_t* r, std::size_t length, const FilterCost& cost) {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < length; ++i) sum += cost.byte[r[i]];
    return sum;
}

void filterRowScalar(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp, const FilterCost& cost,
                     std::uint8_t* const out[kPngFilterTypes], std::uint64_t costs[kPngFilterTypes]) {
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
    for (int t = 0; t < kPngFilterTypes; ++t) costs[t] = residualCostScalar(out[t], length, cost);
}

__attribute__((target("avx2"))) __m256i load(const std::uint8_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}
__attribute__((target("avx2"))) void store(std::uint8_t* p, __m256i v) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
}

__attribute__((target("avx2"))) __m256i absDiff(__m256i x, __m256i y) {
    return _mm256_or_si256(_mm256_subs_epu8(x, y), _mm256_subs_epu8(y, x));
}

__attribute__((target("avx2"))) __m256i lessEqual(__m256i x, __m256i y) {  // unsigned x <= y
    return _mm256_cmpeq_epi8(_mm256_min_epu8(x, y), x);
}

// Paeth on 32 bytes without widening: pa = |b - c|, pb = |a - c|, and
// pc = |(a - c) + (b - c)| is pa + pb when a - c and b - c have the same
// sign (saturated: pc then only needs to stay >= pa and pb) and |pa - pb| when not.
__attribute__((target("avx2"))) __m256i paeth32(__m256i a, __m256i b, __m256i c) {
    const __m256i pa = absDiff(b, c), pb = absDiff(a, c);
    const __m256i aAbove = lessEqual(c, a), bAbove = lessEqual(c, b);
    const __m256i sameSign = _mm256_cmpeq_epi8(aAbove, bAbove);
    const __m256i pc = _mm256_blendv_epi8(absDiff(pa, pb), _mm256_adds_epu8(pa, pb), sameSign);
    const __m256i useA = _mm256_and_si256(lessEqual(pa, pb), lessEqual(pa, pc));
    return _mm256_blendv_epi8(_mm256_blendv_epi8(c, b, lessEqual(pb, pc)), a, useA);
}

struct CostTables {
    __m256i low, high, group;
};

__attribute__((target("avx2"))) __m256i broadcastTable(const std::array<std::uint8_t, 16>& t) {
    return _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t.data())));
}

// group[0] and group[15] are zeroed: those bytes are costed by low and high,
// and the three lookups are then disjoint and can simply be added.
__attribute__((target("avx2"))) CostTables costTables(const FilterCost& cost) {
    std::array<std::uint8_t, 16> group = cost.group;
    group[0] = group[15] = 0;
    return {broadcastTable(cost.low), broadcastTable(cost.high), broadcastTable(group)};
}

// The bit lengths of 32 residual bytes, summed into 4 u64 lanes: bytes
// 0..15 from `low` by the low nibble, 240..255 from `high`, the rest by the
// high nibble from `group`. PSHUFB yields 0 where an index has its top bit
// set; adding 0x70 with saturation sets it for every byte outside the range.
__attribute__((target("avx2"))) __m256i addCost(__m256i sum, __m256i v, const CostTables& t, __m256i keep) {
    const __m256i nibble = _mm256_set1_epi8(0x0f), bias = _mm256_set1_epi8(0x70), zero = _mm256_setzero_si256();
    const __m256i lowIndex = _mm256_adds_epu8(v, bias);
    const __m256i highIndex = _mm256_adds_epu8(_mm256_xor_si256(v, _mm256_set1_epi8(static_cast<char>(0xf0))), bias);
    const __m256i groupBits = _mm256_shuffle_epi8(t.group, _mm256_and_si256(_mm256_srli_epi16(v, 4), nibble));
    const __m256i bits = _mm256_or_si256(groupBits, _mm256_or_si256(_mm256_shuffle_epi8(t.low, lowIndex), _mm256_shuffle_epi8(t.high, highIndex)));
    return _mm256_add_epi64(sum, _mm256_sad_epu8(_mm256_and_si256(bits, keep), zero));
}

__attribute__((target("avx2"))) std::uint64_t laneSum(__m256i v) {
    const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    return static_cast<std::uint64_t>(_mm_cvtsi128_si64(s)) + static_cast<std::uint64_t>(_mm_extract_epi64(s, 1));
}

// Bytes i..i+31 that lie inside the row: all ones, or a prefix for the last block.
__attribute__((target("avx2"))) __m256i keepMask(std::size_t i, std::size_t length) {
    if (i + 32 <= length) return _mm256_set1_epi8(-1);
    const __m256i index = _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
                                           22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
    return _mm256_cmpgt_epi8(_mm256_set1_epi8(static_cast<char>(length - i)), index);
}

__attribute__((target("avx2"))) void filterRowAvx2(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length,
                                                   int bpp, const FilterCost& cost, std::uint8_t* const out[kPngFilterTypes],
                                                   std::uint64_t costs[kPngFilterTypes]) {
    const std::ptrdiff_t b = bpp;
    const __m256i one = _mm256_set1_epi8(1);
    const CostTables tables = costTables(cost);
    __m256i sum[kPngFilterTypes] = {};
    for (std::size_t i = 0; i < length; i += 32) {
        const __m256i keep = keepMask(i, length);
        const __m256i x = load(row + i), a = load(row + i - b), up = load(prior + i), c = load(prior + i - b);
        // floor((a + up) / 2): avg rounds up, so take back the odd bit.
        const __m256i avg = _mm256_sub_epi8(_mm256_avg_epu8(a, up), _mm256_and_si256(_mm256_xor_si256(a, up), one));
        const __m256i r[kPngFilterTypes] = {x, _mm256_sub_epi8(x, a), _mm256_sub_epi8(x, up), _mm256_sub_epi8(x, avg),
                                            _mm256_sub_epi8(x, paeth32(a, up, c))};
        for (int t = 0; t < kPngFilterTypes; ++t) {
            store(out[t] + i, r[t]);
            sum[t] = addCost(sum[t], r[t], tables, keep);
        }
    }
    for (int t = 0; t < kPngFilterTypes; ++t) costs[t] = laneSum(sum[t]);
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

void filterRow(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp, const FilterCost& cost,
               std::uint8_t* const out[kPngFilterTypes], std::uint64_t costs[kPngFilterTypes], bool simd) {
    if (simd && cpuHasAvx2()) filterRowAvx2(row, prior, length, bpp, cost, out, costs);
    else filterRowScalar(row, prior, length, bpp, cost, out, costs);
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
