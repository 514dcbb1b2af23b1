// Length-limited Huffman code lengths and the shaped literal/length code of the fast PNG encoder.
#include "png_huffman.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace glserve {
namespace {

constexpr int kMaxBits = 15;
constexpr std::uint32_t kKraftOne = 1u << kMaxBits;  // Kraft sums in units of 2^-15

// Plain Huffman depths (no limit) by repeatedly joining the two lightest
// nodes; ties go to the lower index so that the result is deterministic.
void huffmanDepths(const std::uint64_t* frequency, int n, std::uint8_t* depth) {
    if (n == 1) {
        depth[0] = 1;
        return;
    }
    std::vector<std::uint64_t> weight(frequency, frequency + n);
    std::vector<int> parent(static_cast<std::size_t>(2 * n), -1);
    std::vector<int> live(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) live[static_cast<std::size_t>(i)] = i;
    while (live.size() > 1) {
        auto lighter = [&](int a, int b) { return weight[static_cast<std::size_t>(a)] < weight[static_cast<std::size_t>(b)] || (weight[static_cast<std::size_t>(a)] == weight[static_cast<std::size_t>(b)] && a < b); };
        std::partial_sort(live.begin(), live.begin() + 2, live.end(), lighter);
        const int a = live[0], b = live[1];
        const int node = static_cast<int>(weight.size());
        weight.push_back(weight[static_cast<std::size_t>(a)] + weight[static_cast<std::size_t>(b)]);
        parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(b)] = node;
        live.erase(live.begin(), live.begin() + 2);
        live.push_back(node);
    }
    for (int i = 0; i < n; ++i) {
        int d = 0;
        for (int v = i; parent[static_cast<std::size_t>(v)] >= 0; v = parent[static_cast<std::size_t>(v)]) ++d;
        depth[i] = static_cast<std::uint8_t>(std::min(d, 255));
    }
}

std::uint32_t kraftUnits(int length) { return kKraftOne >> length; }

}  // namespace

void limitedCodeLengths(const std::uint64_t* frequency, const std::uint8_t* maxLength, int n, std::uint8_t* length) {
    assert(n > 0 && n <= 128);
    huffmanDepths(frequency, n, length);
    std::uint32_t kraft = 0;
    for (int i = 0; i < n; ++i) {
        length[i] = std::clamp<std::uint8_t>(length[i], 1, maxLength[i]);
        kraft += kraftUnits(length[i]);
    }
    // Over-full after clamping: lengthen the rarest of the deepest codes that
    // may still grow; each step frees the least code space, so it overshoots least.
    while (kraft > kKraftOne) {
        int pick = -1;
        for (int i = 0; i < n; ++i) {
            if (length[i] >= maxLength[i]) continue;
            if (pick < 0 || length[i] > length[pick] || (length[i] == length[pick] && frequency[i] < frequency[pick])) pick = i;
        }
        assert(pick >= 0);
        kraft -= kraftUnits(length[pick] + 1);
        ++length[pick];
    }
    // Under-full (zlib refuses incomplete codes): shorten the most frequent
    // code whose shortening still fits. The smallest unit in the sum always
    // fits the gap, so this ends with the sum exactly one.
    while (kraft < kKraftOne) {
        int pick = -1;
        for (int i = 0; i < n; ++i) {
            if (length[i] <= 1 || kraft + kraftUnits(length[i]) > kKraftOne) continue;
            if (pick < 0 || frequency[i] > frequency[pick]) pick = i;
        }
        assert(pick >= 0);
        kraft += kraftUnits(length[pick]);
        --length[pick];
    }
}

void canonicalCodes(const std::uint8_t* length, int n, std::uint16_t* bits) {
    std::array<int, kMaxBits + 1> perLength{};
    for (int i = 0; i < n; ++i) ++perLength[length[i]];
    perLength[0] = 0;
    std::array<std::uint32_t, kMaxBits + 2> next{};
    std::uint32_t code = 0;
    for (int l = 1; l <= kMaxBits; ++l) {
        code = (code + static_cast<std::uint32_t>(perLength[static_cast<std::size_t>(l - 1)])) << 1;
        next[static_cast<std::size_t>(l)] = code;
    }
    for (int i = 0; i < n; ++i) {
        const int l = length[i];
        if (l == 0) {
            bits[i] = 0;
            continue;
        }
        const std::uint32_t c = next[static_cast<std::size_t>(l)]++;
        std::uint32_t reversed = 0;
        for (int k = 0; k < l; ++k) reversed |= ((c >> k) & 1u) << (l - 1 - k);
        bits[i] = static_cast<std::uint16_t>(reversed);
    }
}

LitLenCode buildLitLenCode(const std::array<std::uint64_t, kLitLenSymbols>& counts) {
    // The collapsed alphabet: bytes 0..15, groups 1..14, bytes 240..255, then
    // 256..285. A group is one leaf standing for a complete 16-leaf subtree,
    // so its bytes get the group's length + 4 and the Kraft sum stays exact.
    constexpr int kGroups = 14, kCollapsed = 16 + kGroups + 16 + (kLitLenSymbols - 256);
    std::array<std::uint64_t, kCollapsed> frequency{};
    std::array<std::uint8_t, kCollapsed> maxLength{}, length{};
    auto slot = [](int symbol) { return symbol < 16 ? symbol : symbol < 240 ? 16 + symbol / 16 - 1 : symbol < 256 ? symbol - 240 + 30 : symbol - 256 + 46; };
    for (int s = 0; s < kLitLenSymbols; ++s) frequency[static_cast<std::size_t>(slot(s))] += counts[static_cast<std::size_t>(s)] + 1;
    for (int i = 0; i < kCollapsed; ++i) maxLength[static_cast<std::size_t>(i)] = (i >= 16 && i < 30) ? kMaxBits - 4 : kMaxBits;
    limitedCodeLengths(frequency.data(), maxLength.data(), kCollapsed, length.data());

    LitLenCode code;
    for (int s = 0; s < kLitLenSymbols; ++s) {
        const int i = slot(s);
        code.length[static_cast<std::size_t>(s)] = static_cast<std::uint8_t>(length[static_cast<std::size_t>(i)] + (i >= 16 && i < 30 ? 4 : 0));
    }
    canonicalCodes(code.length.data(), kLitLenSymbols, code.bits.data());
    for (int j = 0; j < 16; ++j) {
        code.lowLength[static_cast<std::size_t>(j)] = code.length[static_cast<std::size_t>(j)];
        code.highLength[static_cast<std::size_t>(j)] = code.length[static_cast<std::size_t>(240 + j)];
        code.groupLength[static_cast<std::size_t>(j)] = code.length[static_cast<std::size_t>(std::clamp(16 * j, 16, 239))];
    }
    return code;
}

}  // namespace glserve
