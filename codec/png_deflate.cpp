#include "png_deflate.h"

#include <libdeflate.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

namespace glserve {
namespace {

struct CompressorDeleter {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// One compressor per level per thread: allocating one costs more than
// compressing a small frame, and they are not thread-safe.
libdeflate_compressor* compressorFor(int level) {
    thread_local std::array<std::unique_ptr<libdeflate_compressor, CompressorDeleter>, 13> compressors;
    auto& c = compressors[static_cast<std::size_t>(level)];
    if (!c) c.reset(libdeflate_alloc_compressor(level));
    if (!c) throw PngError("encodePng(): libdeflate cannot allocate a compressor");
    return c.get();
}

// Our levels 1..9 (zlib's scale) onto libdeflate's 1..12.
int libdeflateLevel(int level) { return level <= 6 ? level : level + (level - 6); }

std::uint8_t paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// Filters one row of `bpp`-byte pixels into out (out[0] is the filter type).
// One loop per type, none of them branching per byte, so that the compiler
// vectorizes None, Sub and Up: the filter pass must not cost what deflate saves.
void filterRow(int type, const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp, std::uint8_t* out) {
    out[0] = static_cast<std::uint8_t>(type);
    std::uint8_t* d = out + 1;
    const std::size_t b = static_cast<std::size_t>(bpp);
    if (!prior && (type == 2 || type == 3 || type == 4)) {
        // First row: the prior row is zeros; Up is None, Average is half of Sub, Paeth is Sub.
        for (std::size_t i = 0; i < b && i < length; ++i) d[i] = row[i];
        for (std::size_t i = b; i < length; ++i)
            d[i] = static_cast<std::uint8_t>(row[i] - (type == 2 ? 0 : type == 3 ? row[i - b] / 2 : row[i - b]));
        return;
    }
    switch (type) {
        case 0:
            std::memcpy(d, row, length);
            break;
        case 1:
            for (std::size_t i = 0; i < b && i < length; ++i) d[i] = row[i];
            for (std::size_t i = b; i < length; ++i) d[i] = static_cast<std::uint8_t>(row[i] - row[i - b]);
            break;
        case 2:
            for (std::size_t i = 0; i < length; ++i) d[i] = static_cast<std::uint8_t>(row[i] - prior[i]);
            break;
        case 3:
            for (std::size_t i = 0; i < b && i < length; ++i) d[i] = static_cast<std::uint8_t>(row[i] - prior[i] / 2);
            for (std::size_t i = b; i < length; ++i)
                d[i] = static_cast<std::uint8_t>(row[i] - ((row[i - b] + prior[i]) >> 1));
            break;
        default:
            for (std::size_t i = 0; i < b && i < length; ++i) d[i] = static_cast<std::uint8_t>(row[i] - prior[i]);
            for (std::size_t i = b; i < length; ++i) d[i] = static_cast<std::uint8_t>(row[i] - paeth(row[i - b], prior[i], prior[i - b]));
            break;
    }
}

// libpng's heuristic for "all": the filter whose output has the smallest sum of |signed bytes|.
int bestFilter(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp, std::vector<std::uint8_t>& scratch) {
    int best = 0;
    unsigned long bestSum = ~0ul;
    scratch.resize(length + 1);
    for (int type = 0; type < 5; ++type) {
        filterRow(type, row, prior, length, bpp, scratch.data());
        unsigned long sum = 0;
        for (std::size_t i = 1; i <= length; ++i) sum += static_cast<unsigned long>(std::abs(static_cast<int>(static_cast<std::int8_t>(scratch[i]))));
        if (sum < bestSum) {
            bestSum = sum;
            best = type;
        }
    }
    return best;
}

int filterType(PngFilter filter) {
    switch (filter) {
        case PngFilter::None: return 0;
        case PngFilter::Sub: return 1;
        case PngFilter::Up: return 2;
        case PngFilter::Average: return 3;
        case PngFilter::Paeth: return 4;
        case PngFilter::All: return -1;
    }
    return 2;
}

void putBigEndian(std::string& out, std::uint32_t v) {
    const char bytes[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    out.append(bytes, 4);
}

void putChunk(std::string& out, const char type[4], const std::uint8_t* data, std::size_t length) {
    putBigEndian(out, static_cast<std::uint32_t>(length));
    const std::size_t typeAt = out.size();
    out.append(type, 4);
    out.append(reinterpret_cast<const char*>(data), length);
    const auto crc = libdeflate_crc32(0, out.data() + typeAt, length + 4);
    putBigEndian(out, static_cast<std::uint32_t>(crc));
}

// Frame-sized scratch buffers, shared by the encoding threads: a few are kept,
// so that no request allocates (and no thread's arena keeps) its own.
class ScratchPool {
public:
    std::vector<std::uint8_t> take(std::size_t size) {
        std::vector<std::uint8_t> buffer;
        {
            const std::lock_guard lock(mutex_);
            if (!spare_.empty()) {
                buffer = std::move(spare_.back());
                spare_.pop_back();
            }
        }
        buffer.resize(size);
        return buffer;
    }
    void give(std::vector<std::uint8_t> buffer) {
        const std::lock_guard lock(mutex_);
        if (spare_.size() < kKept) spare_.push_back(std::move(buffer));
    }

private:
    static constexpr std::size_t kKept = 8;
    std::mutex mutex_;
    std::vector<std::vector<std::uint8_t>> spare_;
};

ScratchPool& scratchPool() {
    static ScratchPool pool;
    return pool;
}

}  // namespace

std::string encodePngWithLibdeflate(const Image& image, const PngOptions& options, bool stripAlpha) {
    const int bpp = stripAlpha ? 3 : image.channels;
    const std::size_t rowLength = static_cast<std::size_t>(image.width) * bpp;
    std::vector<std::uint8_t> raw = scratchPool().take((rowLength + 1) * static_cast<std::size_t>(image.height));
    std::vector<std::uint8_t> packed(stripAlpha ? rowLength * 2 : 0), scratch;

    // Pixels of row y as they go into the file (RGB when alpha is dropped).
    auto pixelsOf = [&](int y, std::uint8_t* buffer) -> const std::uint8_t* {
        const std::uint8_t* src = image.row(y).data();
        if (!stripAlpha) return src;
        for (int x = 0; x < image.width; ++x) {
            buffer[3 * x] = src[4 * x];
            buffer[3 * x + 1] = src[4 * x + 1];
            buffer[3 * x + 2] = src[4 * x + 2];
        }
        return buffer;
    };
    const int fixedType = filterType(options.filter);
    const std::uint8_t* prior = nullptr;
    for (int y = 0; y < image.height; ++y) {
        // Alternate between two packed rows so the prior row stays valid.
        std::uint8_t* buffer = stripAlpha ? packed.data() + (y % 2) * rowLength : nullptr;
        const std::uint8_t* row = pixelsOf(y, buffer);
        const int type = fixedType >= 0 ? fixedType : bestFilter(row, prior, rowLength, bpp, scratch);
        filterRow(type, row, prior, rowLength, bpp, raw.data() + static_cast<std::size_t>(y) * (rowLength + 1));
        prior = row;
    }

    libdeflate_compressor* compressor = compressorFor(libdeflateLevel(options.level));
    std::vector<std::uint8_t> compressed = scratchPool().take(libdeflate_zlib_compress_bound(compressor, raw.size()));
    const std::size_t compressedSize = libdeflate_zlib_compress(compressor, raw.data(), raw.size(), compressed.data(), compressed.size());
    scratchPool().give(std::move(raw));
    if (compressedSize == 0) {
        scratchPool().give(std::move(compressed));
        throw PngError("encodePng(): libdeflate could not compress the frame");
    }

    std::string out;
    out.reserve(compressedSize + 64);
    out.append("\x89PNG\r\n\x1a\n", 8);
    const auto w = static_cast<std::uint32_t>(image.width), h = static_cast<std::uint32_t>(image.height);
    const std::uint8_t ihdr[13] = {std::uint8_t(w >> 24), std::uint8_t(w >> 16), std::uint8_t(w >> 8), std::uint8_t(w),
                                   std::uint8_t(h >> 24), std::uint8_t(h >> 16), std::uint8_t(h >> 8), std::uint8_t(h),
                                   8, std::uint8_t(bpp == 3 ? 2 : 6), 0, 0, 0};
    putChunk(out, "IHDR", ihdr, sizeof ihdr);
    putChunk(out, "IDAT", compressed.data(), compressedSize);
    putChunk(out, "IEND", nullptr, 0);
    scratchPool().give(std::move(compressed));
    return out;
}

}  // namespace glserve
