// PNG encoding of rendered frames and decoding of textures and test images, with libpng; no GL.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "model/image.h"

namespace glserve {

// Which PNG row filter libpng may use; All lets it try every filter per row (its default).
enum class PngFilter { None, Sub, Up, Average, Paeth, All };

std::optional<PngFilter> parsePngFilter(std::string_view name);
std::string_view pngFilterName(PngFilter filter);

// Who writes the compressed image data: libpng (zlib), our own filter pass
// feeding libdeflate, or our own encoder (fast_png.h: SIMD filters chosen per
// row, one Huffman code, zero runs as distance-1 matches). Fast answers the
// default options (level 1, filter none: "as fast as it gets"); any other
// level or filter is an explicit zlib setting and goes to the libdeflate path
// (level 0 to libpng), so Fast never ignores what a request asked for.
enum class PngEngine { Libpng, Libdeflate, Fast };

std::optional<PngEngine> parsePngEngine(std::string_view name);
std::string_view pngEngineName(PngEngine engine);

// The defaults are the fastest encoding measured on rendered frames
// (bench/results/png_fast.md); with the libdeflate engine they mean level 1,
// unfiltered (bench/results/png.md: 2.0 ms and 110 KiB at 512x512).
struct PngOptions {
    int level = 1;                          // 0..9, zlib's scale
    PngFilter filter = PngFilter::None;     // libdeflate matches unfiltered RGB rows best
    bool dropOpaqueAlpha = true;            // write RGB when every alpha byte is 255
    PngEngine engine = PngEngine::Fast;
};

struct PngError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Where libpng's warnings go (a damaged ancillary chunk, an odd iCCP profile):
// not errors, but worth a log line. Default: a line on stderr. The server sets
// its log here; codec/ cannot depend on server/. Safe from any thread; returns
// the previous sink, so a test can put it back.
using PngWarningSink = std::function<void(std::string_view)>;
PngWarningSink setPngWarningSink(PngWarningSink sink);

// Encodes an RGBA or RGB image; throws PngError on a libpng failure.
std::string encodePng(const Image& image, const PngOptions& options = {});

// Decodes any PNG libpng reads (palette, gray, 16-bit, interlaced) into RGBA8.
// Throws PngError naming what is wrong; refuses, from the header, images
// with a side over maxSide or more than maxPixels pixels.
Image decodePng(std::string_view bytes, int maxSide = 8192, std::uint64_t maxPixels = UINT64_MAX);

}  // namespace glserve
