#include "png_codec.h"

#include "fast_png.h"
#include "png_deflate.h"
#include "png_filters.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <utility>
#include <vector>

namespace glserve {
namespace {

// libpng reports errors by longjmp; we keep the message here and throw once
// control is back in C++ frames, so no exception crosses libpng's C code.
struct ErrorState {
    char message[256] = "unknown libpng error";
};

void onError(png_structp png, png_const_charp message) {
    auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
    std::snprintf(state->message, sizeof state->message, "%s", message);
    png_longjmp(png, 1);
}

struct WarningSink {
    std::mutex mutex;
    PngWarningSink sink = [](std::string_view message) { std::cerr << message << "\n"; };
};

WarningSink& warningSink() {
    static auto* sink = new WarningSink;  // leaked: a codec used while statics die still finds it
    return *sink;
}

// Warnings are not errors for us, but they are said: a damaged chunk in a
// texture should not pass unnoticed. No exception may leave this C callback.
void onWarning(png_structp, png_const_charp message) noexcept {
    try {
        PngWarningSink sink;
        {
            const std::lock_guard lock(warningSink().mutex);
            sink = warningSink().sink;
        }
        if (sink) sink(std::string("libpng: ") + (message ? message : "(no message)"));
    } catch (...) {
    }
}

// Owns the libpng write structs; destroyed on every path, longjmp included.
struct WriteStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

struct ReadStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

void appendToString(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::string*>(png_get_io_ptr(png));
    out->append(reinterpret_cast<const char*>(data), length);
}

void noFlush(png_structp) {}

struct ReadCursor {
    std::string_view bytes;
    std::size_t offset = 0;
};

void readFromCursor(png_structp png, png_bytep data, png_size_t length) {
    auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
    if (cursor->bytes.size() - cursor->offset < length) png_error(png, "PNG data ends early (truncated file)");
    std::memcpy(data, cursor->bytes.data() + cursor->offset, length);
    cursor->offset += length;
}

int libpngFilterFlags(PngFilter filter) {
    switch (filter) {
        case PngFilter::None: return PNG_FILTER_NONE;
        case PngFilter::Sub: return PNG_FILTER_SUB;
        case PngFilter::Up: return PNG_FILTER_UP;
        case PngFilter::Average: return PNG_FILTER_AVG;
        case PngFilter::Paeth: return PNG_FILTER_PAETH;
        case PngFilter::All: return PNG_ALL_FILTERS;
    }
    return PNG_ALL_FILTERS;
}

bool alphaIsOpaque(const Image& image) {
    return image.channels != 4 || glserve::alphaIsOpaque(image.pixels.data(), image.pixels.size() / 4, true);
}

// Fast takes the default options only (see PngEngine).
bool fastEngineApplies(const PngOptions& options) {
    return options.engine == PngEngine::Fast && options.level == 1 && options.filter == PngFilter::None;
}

}  // namespace

PngWarningSink setPngWarningSink(PngWarningSink sink) {
    const std::lock_guard lock(warningSink().mutex);
    return std::exchange(warningSink().sink, std::move(sink));
}

std::optional<PngFilter> parsePngFilter(std::string_view name) {
    for (auto f : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average, PngFilter::Paeth,
                   PngFilter::All})
        if (pngFilterName(f) == name) return f;
    return std::nullopt;
}

std::optional<PngEngine> parsePngEngine(std::string_view name) {
    if (name == "libpng") return PngEngine::Libpng;
    if (name == "libdeflate") return PngEngine::Libdeflate;
    if (name == "fast") return PngEngine::Fast;
    return std::nullopt;
}

std::string_view pngEngineName(PngEngine engine) {
    switch (engine) {
        case PngEngine::Libpng: return "libpng";
        case PngEngine::Libdeflate: return "libdeflate";
        case PngEngine::Fast: return "fast";
    }
    return "fast";
}

std::string_view pngFilterName(PngFilter filter) {
    switch (filter) {
        case PngFilter::None: return "none";
        case PngFilter::Sub: return "sub";
        case PngFilter::Up: return "up";
        case PngFilter::Average: return "avg";
        case PngFilter::Paeth: return "paeth";
        case PngFilter::All: return "all";
    }
    return "all";
}

std::string encodePng(const Image& image, const PngOptions& options) {
    if (image.width <= 0 || image.height <= 0 || (image.channels != 3 && image.channels != 4) ||
        image.pixels.size() != image.rowBytes() * static_cast<std::size_t>(image.height))
        throw PngError("encodePng(): image is empty or its pixel buffer does not match its size");
    if (options.level < 0 || options.level > 9) throw PngError("encodePng(): zlib level must be 0..9");

    const bool stripAlpha = image.channels == 4 && options.dropOpaqueAlpha && alphaIsOpaque(image);
    if (fastEngineApplies(options)) {
        std::string out;
        encodeFastPng(image, stripAlpha, out);
        return out;
    }
    if (options.engine != PngEngine::Libpng && options.level > 0) return encodePngWithLibdeflate(image, options, stripAlpha);
    std::vector<png_const_bytep> rows(static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) rows[static_cast<std::size_t>(y)] = image.row(y).data();

    std::string out;
    out.reserve(image.pixels.size() / 4);
    ErrorState error;
    WriteStructs s;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, onError, onWarning);
    if (!s.png) throw PngError("encodePng(): out of memory creating the libpng writer");
    s.info = png_create_info_struct(s.png);
    if (!s.info) throw PngError("encodePng(): out of memory creating the libpng info");
    if (setjmp(png_jmpbuf(s.png))) throw PngError(std::string("encodePng(): ") + error.message);

    png_set_write_fn(s.png, &out, appendToString, noFlush);
    png_set_compression_level(s.png, options.level);
    png_set_filter(s.png, PNG_FILTER_TYPE_BASE, libpngFilterFlags(options.filter));
    // Z_RLE (3) finds the long runs of rendered frames as well as the default
    // strategy at a fraction of the time; level 0 stores, where it is moot.
    if (options.level > 0 && options.level < 6) png_set_compression_strategy(s.png, 3);
    const int colorType = (image.channels == 3 || stripAlpha) ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
    png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 colorType, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(s.png, s.info);
    if (stripAlpha) png_set_filler(s.png, 0, PNG_FILLER_AFTER);  // libpng drops the 4th byte as it writes
    png_write_rows(s.png, const_cast<png_bytepp>(rows.data()), static_cast<png_uint_32>(image.height));
    png_write_end(s.png, nullptr);
    return out;
}

Image decodePng(std::string_view bytes, int maxSide, std::uint64_t maxPixels) {
    if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
        throw PngError("decodePng(): not a PNG file (bad signature)");
    // The size as the header claims it, refused with the limit it passes
    // before libpng reads on (its own user limits stay as a second guard).
    if (bytes.size() >= 24 && bytes.substr(12, 4) == "IHDR") {
        auto be32 = [&](std::size_t at) {
            std::uint32_t v = 0;
            for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
            return v;
        };
        const std::uint32_t width = be32(16), height = be32(20);
        const std::string size = std::to_string(width) + "x" + std::to_string(height);
        if (width > static_cast<std::uint32_t>(maxSide) || height > static_cast<std::uint32_t>(maxSide))
            throw PngError("decodePng(): " + size + ", over the limit of " + std::to_string(maxSide) + " a side");
        if (std::uint64_t(width) * height > maxPixels)
            throw PngError("decodePng(): " + size + " pixels, over the " + std::to_string(maxPixels) + " the memory limit leaves");
    }

    ErrorState error;
    ReadStructs s;
    ReadCursor cursor{bytes, 0};
    Image image;
    std::vector<png_bytep> rows;
    s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, onError, onWarning);
    if (!s.png) throw PngError("decodePng(): out of memory creating the libpng reader");
    s.info = png_create_info_struct(s.png);
    if (!s.info) throw PngError("decodePng(): out of memory creating the libpng info");
    if (setjmp(png_jmpbuf(s.png))) throw PngError(std::string("decodePng(): ") + error.message);

    png_set_read_fn(s.png, &cursor, readFromCursor);
    png_set_user_limits(s.png, static_cast<png_uint_32>(maxSide), static_cast<png_uint_32>(maxSide));
    png_set_chunk_malloc_max(s.png, 8u << 20);
    png_read_info(s.png, s.info);
    const std::uint64_t pixels = std::uint64_t(png_get_image_width(s.png, s.info)) * png_get_image_height(s.png, s.info);
    if (pixels > maxPixels) {
        // A plain buffer: png_error jumps back to the setjmp above, past any destructor.
        char why[160];
        std::snprintf(why, sizeof why, "%ux%u pixels, over the %llu the memory limit leaves", png_get_image_width(s.png, s.info),
                      png_get_image_height(s.png, s.info), static_cast<unsigned long long>(maxPixels));
        png_error(s.png, why);
    }

    const int colorType = png_get_color_type(s.png, s.info);
    const int bitDepth = png_get_bit_depth(s.png, s.info);
    if (colorType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
    if (colorType == PNG_COLOR_TYPE_GRAY && bitDepth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
    if (png_get_valid(s.png, s.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(s.png);
    if (bitDepth == 16) png_set_strip_16(s.png);
    if (colorType == PNG_COLOR_TYPE_GRAY || colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(s.png);
    png_set_filler(s.png, 0xff, PNG_FILLER_AFTER);  // no-op where alpha already exists
    png_set_interlace_handling(s.png);
    png_read_update_info(s.png, s.info);

    image = Image(static_cast<int>(png_get_image_width(s.png, s.info)),
                  static_cast<int>(png_get_image_height(s.png, s.info)), 4);
    if (png_get_rowbytes(s.png, s.info) != image.rowBytes()) png_error(s.png, "unexpected row size after transforms");
    rows.resize(static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) rows[static_cast<std::size_t>(y)] = image.row(y).data();
    png_read_image(s.png, rows.data());
    png_read_end(s.png, nullptr);
    return image;
}

}  // namespace glserve
