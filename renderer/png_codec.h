// PNG encoding of rendered frames and decoding of textures and test images, with libpng; no GL.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "image.h"

namespace glserve {

// Which PNG row filter libpng may use; All lets it try every filter per row (its default).
enum class PngFilter { None, Sub, Up, Average, Paeth, All };

std::optional<PngFilter> parsePngFilter(std::string_view name);
std::string_view pngFilterName(PngFilter filter);

struct PngOptions {
    int level = 1;                      // zlib level 0..9; 1 is ~5x faster than libpng's 6 on frames
    PngFilter filter = PngFilter::Up;   // UP suits smooth rendered rows
    bool dropOpaqueAlpha = true;        // write RGB when every alpha byte is 255
};

struct PngError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Encodes an RGBA or RGB image; throws PngError on a libpng failure.
std::string encodePng(const Image& image, const PngOptions& options = {});

// Decodes any PNG libpng reads (palette, gray, 16-bit, interlaced) into RGBA8.
// Throws PngError naming what is wrong; refuses images larger than maxSide.
Image decodePng(std::string_view bytes, int maxSide = 8192);

}  // namespace glserve
