// The fast PNG encoder: sampled histogram -> shaped Huffman code -> one pass of filter, choose, code.
#include "fast_png.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "deflate_bits.h"
#include "png_checksum.h"
#include "png_filters.h"
#include "png_huffman.h"

namespace glserve {
namespace {

// Rows whose statistics choose the code: enough to see the frame's content,
// few enough to cost a small share of the encode.
constexpr int kSampleRows = 16;
// In the sampled statistics a run of this many zero bytes counts as a match
// (the coder decides per run with the real code lengths).
constexpr std::size_t kSampleMinRun = 6;
constexpr std::size_t kMaxMatch = 258, kMinMatch = 3;

// DEFLATE length codes 257..285: the first length of each and its extra bits (RFC 1951 3.2.5).
constexpr std::array<std::uint16_t, 29> kLengthBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                       31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};

int lengthCode(std::size_t length) {  // index into kLengthBase, for 3..258
    int code = 28;
    while (kLengthBase[static_cast<std::size_t>(code)] > length) --code;
    return code;
}

// Zero runs at least this long are always coded as matches (the window
// test in longRunStarts spans two mask words, hence the cap).
constexpr std::size_t kMaxLongRun = 32;

// Every code the coder writes, looked up once per symbol.
struct SymbolTables {
    std::array<std::uint32_t, 256> literal{};  // code bits | length << 16
    // A match of distance 1 and length L (3..258): length code, extra bits,
    // and the one-bit distance code, as bits | total length << 32.
    std::array<std::uint64_t, kMaxMatch + 1> match{};
    // Zero runs this long or longer become one zero literal and matches
    // copying it; shorter ones stay literals inside their stretch of literals.
    std::size_t longRun = kMaxLongRun;
    std::uint32_t endOfBlock = 0;
};

SymbolTables symbolTables(const LitLenCode& code) {
    SymbolTables t;
    for (int b = 0; b < 256; ++b)
        t.literal[static_cast<std::size_t>(b)] = code.bits[static_cast<std::size_t>(b)] | std::uint32_t{code.length[static_cast<std::size_t>(b)]} << 16;
    for (std::size_t len = kMinMatch; len <= kMaxMatch; ++len) {
        const int c = len == kMaxMatch ? 28 : lengthCode(len);
        const std::size_t sym = 257 + static_cast<std::size_t>(c);
        const unsigned extra = kLengthExtra[static_cast<std::size_t>(c)], codeLength = code.length[sym];
        const std::uint64_t bits = code.bits[sym] | (std::uint64_t{len - kLengthBase[static_cast<std::size_t>(c)]} << codeLength);
        // The distance code is the single 1-bit code 0: nothing to OR in.
        t.match[len] = bits | std::uint64_t{codeLength + extra + 1} << 32;
    }
    // The shortest run from which on a match is always cheaper than literals.
    const unsigned zero = code.length[0];
    for (std::size_t r = kMaxLongRun; r > kMinMatch + 1; --r) {
        if (zero + (t.match[r - 2] >> 32) >= (r - 1) * zero) break;
        t.longRun = r - 1;
    }
    t.endOfBlock = code.bits[256] | std::uint32_t{code.length[256]} << 16;
    return t;
}

FilterCost filterCost(const LitLenCode& code) {
    FilterCost cost;
    cost.low = code.lowLength;
    cost.high = code.highLength;
    cost.group = code.groupLength;
    std::copy_n(code.length.begin(), 256, cost.byte.begin());
    return cost;
}

// Padded rows and the five filtered candidates of one row; allocated per
// encode (a few rows, not a frame).
class RowBuffers {
public:
    explicit RowBuffers(std::size_t length) : pixelStride_(kRowPad + length + kRowPad),
                                     residualStride_(1 + length + kRowPad),
                                     storage_(2 * pixelStride_ + kPngFilterTypes * residualStride_),
                                     mask_((length + 1) / 64 + 1), starts_(mask_.size()) {
        current_ = storage_.data() + kRowPad;
        prior_ = current_ + pixelStride_;
        for (int t = 0; t < kPngFilterTypes; ++t)
            residual_[static_cast<std::size_t>(t)] = storage_.data() + 2 * pixelStride_ + static_cast<std::size_t>(t) * residualStride_ + 1;
    }
    std::uint8_t* current() { return current_; }
    std::uint8_t* prior() { return prior_; }
    void advance() { std::swap(current_, prior_); }
    void clearPrior() { std::memset(prior_ - kRowPad, 0, pixelStride_); }
    std::uint8_t* const* residuals() const { return residual_.data(); }
    // The row as it enters the zlib stream: filter type byte, then residuals.
    std::uint8_t* stream(int type) {
        std::uint8_t* s = residual_[static_cast<std::size_t>(type)] - 1;
        s[0] = static_cast<std::uint8_t>(type);
        return s;
    }
    std::uint64_t* mask() { return mask_.data(); }
    std::uint64_t* starts() { return starts_.data(); }

private:
    std::size_t pixelStride_, residualStride_;
    std::vector<std::uint8_t> storage_;
    std::vector<std::uint64_t> mask_, starts_;
    std::uint8_t* current_ = nullptr;
    std::uint8_t* prior_ = nullptr;
    std::array<std::uint8_t*, kPngFilterTypes> residual_{};
};

struct Layout {
    int width, height, sourceChannels, channels;
    std::size_t length;  // bytes per row in the file, filter byte excluded
};

void loadRow(const Image& image, const Layout& layout, int y, std::uint8_t* dst, bool simd) {
    packRow(image.row(y).data(), layout.width, layout.sourceChannels, layout.channels, dst, simd);
}

int cheapestFilter(RowBuffers& rows, const Layout& layout, const FilterCost& cost, bool simd) {
    std::uint64_t costs[kPngFilterTypes];
    filterRow(rows.current(), rows.prior(), layout.length, layout.channels, cost, rows.residuals(), costs, simd);
    int best = 0;  // ties go to the lower filter type
    for (int t = 1; t < kPngFilterTypes; ++t)
        if (costs[t] < costs[best]) best = t;
    return best;
}

// A first guess for choosing filters in the sample, in the code's shape:
// about one bit more per doubling of a residual's magnitude.
FilterCost guessedCost() {
    FilterCost cost;
    for (int j = 0; j < 16; ++j) {
        cost.low[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(2 + std::bit_width(static_cast<unsigned>(j)));
        cost.high[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(2 + std::bit_width(static_cast<unsigned>(16 - j)));
        cost.group[static_cast<std::size_t>(j)] = 9;
    }
    for (int b = 0; b < 256; ++b)
        cost.byte[static_cast<std::size_t>(b)] = b < 16 ? cost.low[static_cast<std::size_t>(b)] : b >= 240 ? cost.high[static_cast<std::size_t>(b - 240)] : cost.group[static_cast<std::size_t>(b / 16)];
    return cost;
}

// --- the coder ------------------------------------------------------------

void putLiteral(BitWriter& w, std::uint32_t entry) { w.put(entry & 0xffff, entry >> 16); }

// Literals of at most 15 bits: three fit between flushes.
void writeLiterals(BitWriter& w, const std::uint8_t* p, std::size_t k, const SymbolTables& t) {
    std::size_t j = 0;
    for (; j + 3 <= k; j += 3) {
        putLiteral(w, t.literal[p[j]]);
        putLiteral(w, t.literal[p[j + 1]]);
        putLiteral(w, t.literal[p[j + 2]]);
        w.flush();
    }
    for (; j < k; ++j) {
        putLiteral(w, t.literal[p[j]]);
        w.flush();
    }
}

// A long zero run of r bytes: one zero literal, then distance-1 matches copying it.
void writeZeroRun(BitWriter& w, std::size_t r, const SymbolTables& t) {
    putLiteral(w, t.literal[0]);
    w.flush();
    for (std::size_t left = r - 1; left > 0;) {
        // Never leave a tail shorter than a match can be.
        const std::size_t m = left >= kMaxMatch + kMinMatch ? kMaxMatch : left > kMaxMatch ? left - kMinMatch : left;
        const std::uint64_t e = t.match[m];
        w.write(e & 0xffffffffu, static_cast<unsigned>(e >> 32));
        left -= m;
    }
}

// Length of the zero run at i, from the nonzero mask (its last word has
// every bit past the row set, so the scan stops there).
std::size_t zeroRunAt(const std::uint64_t* mask, std::size_t i) {
    std::size_t word = i / 64, r = 0;
    std::uint64_t m = mask[word] >> (i % 64);
    std::size_t bitsLeft = 64 - i % 64;
    while (m == 0) {
        r += bitsLeft;
        m = mask[++word];
        bitsLeft = 64;
    }
    return r + static_cast<std::size_t>(std::countr_zero(m));
}

// starts bit i: bytes i .. i + run - 1 are all zero (run <= 64), from the
// nonzero mask of `words` words, by doubling windows: ANDing a window mask
// with itself shifted by `step` <= its width widens it by `step`. Finding
// long runs by bit tricks keeps the coder's branches to one per long run.
void longRunStarts(const std::uint64_t* nonzero, std::size_t words, std::size_t run, std::uint64_t* starts) {
    for (std::size_t k = 0; k < words; ++k) starts[k] = ~nonzero[k];
    for (std::size_t have = 1; have < run;) {
        const std::size_t step = std::min(have, run - have);
        for (std::size_t k = 0; k < words; ++k) {  // starts[k + 1] is still the previous width's
            const std::uint64_t next = k + 1 < words ? starts[k + 1] : 0;
            starts[k] &= (starts[k] >> step) | (next << (64 - step));
        }
        have += step;
    }
}

std::size_t nextSetBit(const std::uint64_t* bits, std::size_t words, std::size_t i, std::size_t none) {
    std::size_t word = i / 64;
    if (word >= words) return none;
    std::uint64_t m = bits[word] & (~std::uint64_t{0} << (i % 64));
    while (m == 0) {
        if (++word >= words) return none;
        m = bits[word];
    }
    return word * 64 + static_cast<std::size_t>(std::countr_zero(m));
}

void countLength(std::size_t r, std::array<std::uint64_t, kLitLenSymbols>& counts) {
    for (std::size_t left = r - 1; left > 0;) {
        const std::size_t m = left >= kMaxMatch + kMinMatch ? kMaxMatch : left > kMaxMatch ? left - kMinMatch : left;
        ++counts[257 + static_cast<std::size_t>(m == kMaxMatch ? 28 : lengthCode(m))];
        left -= m;
    }
}

// The symbols writeRow would write for a row, with long runs from kSampleMinRun on.
void countRow(const std::uint8_t* s, std::size_t n, std::uint64_t* mask, std::uint64_t* starts, bool simd,
              std::array<std::uint64_t, kLitLenSymbols>& counts) {
    const std::size_t words = n / 64 + 1;
    nonzeroMask(s, n, mask, simd);
    longRunStarts(mask, words, kSampleMinRun, starts);
    for (std::size_t i = 0;;) {
        const std::size_t p = nextSetBit(starts, words, i, n);
        for (; i < p; ++i) ++counts[s[i]];
        if (p >= n) return;
        const std::size_t r = zeroRunAt(mask, p);
        ++counts[0];
        countLength(r, counts);
        i = p + r;
    }
}

// One row of the stream: stretches of literals (short zero runs included)
// between the long zero runs.
void writeRow(BitWriter& w, const std::uint8_t* s, std::size_t n, const std::uint64_t* mask, std::uint64_t* starts,
              const SymbolTables& t) {
    const std::size_t words = n / 64 + 1;
    longRunStarts(mask, words, t.longRun, starts);
    for (std::size_t i = 0;;) {
        const std::size_t p = nextSetBit(starts, words, i, n);
        writeLiterals(w, s + i, p - i, t);
        if (p >= n) return;
        const std::size_t r = zeroRunAt(mask, p);
        writeZeroRun(w, r, t);
        i = p + r;
    }
}

// The symbol statistics of evenly spaced rows, each filtered as the guess prefers.
std::array<std::uint64_t, kLitLenSymbols> sampleCounts(const Image& image, const Layout& layout, RowBuffers& rows, bool simd) {
    std::array<std::uint64_t, kLitLenSymbols> counts{};
    const FilterCost guess = guessedCost();
    const int step = std::max(1, layout.height / kSampleRows);
    for (int y = step / 2; y < layout.height; y += step) {
        rows.clearPrior();
        if (y > 0) loadRow(image, layout, y - 1, rows.prior(), simd);
        loadRow(image, layout, y, rows.current(), simd);
        const int type = cheapestFilter(rows, layout, guess, simd);
        countRow(rows.stream(type), layout.length + 1, rows.mask(), rows.starts(), simd, counts);
    }
    ++counts[256];
    return counts;
}

// The dynamic block header: all 286 literal/length lengths, one distance
// code, and the code-length code fixed at 4 bits for lengths 0..15 (16
// symbols of 4 bits: complete, and no repeat codes needed).
void writeBlockHeader(BitWriter& w, const LitLenCode& code) {
    w.write(1 | 2 << 1, 3);  // BFINAL, BTYPE = dynamic
    w.write(kLitLenSymbols - 257, 5);
    w.write(0, 5);   // one distance code
    w.write(15, 4);  // 19 code-length codes
    constexpr std::array<std::uint8_t, 19> order = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    std::array<std::uint8_t, 19> clLength{};
    std::array<std::uint16_t, 19> clBits{};
    for (int i = 0; i < 16; ++i) clLength[static_cast<std::size_t>(i)] = 4;
    canonicalCodes(clLength.data(), 19, clBits.data());
    for (std::uint8_t s : order) w.write(clLength[s], 3);
    for (std::uint8_t l : code.length) w.write(clBits[l], 4);
    w.write(clBits[1], 4);  // the distance code's length: 1
}

void putBigEndian(std::uint8_t* p, std::uint32_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 24);
    p[1] = static_cast<std::uint8_t>(v >> 16);
    p[2] = static_cast<std::uint8_t>(v >> 8);
    p[3] = static_cast<std::uint8_t>(v);
}

std::uint8_t* bytes(std::string& s) { return reinterpret_cast<std::uint8_t*>(s.data()); }

// Grows `out` so that `need` bytes fit past `position` (doubling: amortised).
void reserveBytes(std::string& out, std::size_t position, std::size_t need, BitWriter& w) {
    if (out.size() < position + need) out.resize(std::max(position + need, 2 * out.size()));
    w.data = bytes(out);
}

// Signature and IHDR: 33 bytes.
std::size_t writeHeader(std::uint8_t* p, const Layout& layout, bool simd) {
    std::memcpy(p, "\x89PNG\r\n\x1a\n", 8);
    putBigEndian(p + 8, 13);
    std::memcpy(p + 12, "IHDR", 4);
    putBigEndian(p + 16, static_cast<std::uint32_t>(layout.width));
    putBigEndian(p + 20, static_cast<std::uint32_t>(layout.height));
    const std::uint8_t rest[5] = {8, static_cast<std::uint8_t>(layout.channels == 3 ? 2 : 6), 0, 0, 0};
    std::memcpy(p + 24, rest, 5);
    putBigEndian(p + 29, crc32(0, p + 12, 17, simd));
    return 33;
}

}  // namespace

void encodeFastPng(const Image& image, bool dropAlpha, std::string& out, const FastPngOptions& options) {
    if (image.width <= 0 || image.height <= 0 || (image.channels != 3 && image.channels != 4) ||
        image.pixels.size() != image.rowBytes() * static_cast<std::size_t>(image.height))
        throw std::invalid_argument("encodeFastPng(): image is empty or its pixel buffer does not match its size");
    const bool simd = options.simd;
    const int channels = dropAlpha && image.channels == 4 ? 3 : image.channels;
    const Layout layout{image.width, image.height, image.channels, channels,
                        static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels)};
    RowBuffers rows(layout.length);
    const LitLenCode code = buildLitLenCode(sampleCounts(image, layout, rows, simd));
    const SymbolTables tables = symbolTables(code);
    const FilterCost cost = filterCost(code);

    // Worst case per row: 15 bits per byte, plus the flush slack.
    const std::size_t rowNeed = 2 * (layout.length + 1) + 16;
    BitWriter w;
    reserveBytes(out, 0, std::max<std::size_t>(layout.length * static_cast<std::size_t>(layout.height) / 4, 4096), w);
    w.position = writeHeader(w.data, layout, simd);
    const std::size_t idat = w.position;
    w.position += 8;  // length and type, filled in at the end
    w.write(0x78, 8);  // zlib header: deflate, 32 KiB window, check bits for 0x7801
    w.write(0x01, 8);
    writeBlockHeader(w, code);

    std::uint32_t adler = 1;
    rows.clearPrior();
    for (int y = 0; y < layout.height; ++y) {
        loadRow(image, layout, y, rows.current(), simd);
        const int type = cheapestFilter(rows, layout, cost, simd);
        const std::uint8_t* s = rows.stream(type);
        const std::size_t n = layout.length + 1;
        adler = adler32(adler, s, n, simd);
        nonzeroMask(s, n, rows.mask(), simd);
        reserveBytes(out, w.position, rowNeed, w);
        writeRow(w, s, n, rows.mask(), rows.starts(), tables);
        rows.advance();
    }
    reserveBytes(out, w.position, 64, w);
    putLiteral(w, tables.endOfBlock);
    w.flush();
    w.alignToByte();
    for (int shift = 24; shift >= 0; shift -= 8) w.write((adler >> shift) & 0xff, 8);

    std::uint8_t* p = w.data;
    const std::size_t dataLength = w.position - idat - 8;
    putBigEndian(p + idat, static_cast<std::uint32_t>(dataLength));
    std::memcpy(p + idat + 4, "IDAT", 4);
    putBigEndian(p + w.position, crc32(0, p + idat + 4, dataLength + 4, simd));
    std::memcpy(p + w.position + 4, "\0\0\0\0IEND\xae\x42\x60\x82", 12);
    out.resize(w.position + 16);
}

}  // namespace glserve
