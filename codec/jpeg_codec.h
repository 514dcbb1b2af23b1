// JPEG encoding of frames (interaction) and decoding of model textures, with libjpeg-turbo; no GL.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "model/image.h"

namespace glserve {

// Chroma subsampling: 4:2:0 halves colour resolution both ways (the smaller
// frame), 4:4:4 keeps it (sharper coloured edges, about 1.5x the bytes).
enum class ChromaSubsampling { S420, S444 };

std::optional<ChromaSubsampling> parseChromaSubsampling(std::string_view name);
std::string_view chromaSubsamplingName(ChromaSubsampling subsampling);

struct JpegOptions {
    int quality = 85;  // 1..100, libjpeg's scale
    ChromaSubsampling subsampling = ChromaSubsampling::S420;
};

struct JpegError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Encodes an RGBA (alpha ignored) or RGB image, in either row order; throws
// JpegError on bad options or a libjpeg-turbo failure. Each thread keeps one
// compressor, so the hot path allocates only the output.
std::string encodeJpeg(const Image& image, const JpegOptions& options = {});

// Decodes a baseline or progressive JPEG (gray, YCbCr or CMYK) into RGBA8;
// refuses images larger than maxSide before allocating their pixels, and
// progressive files with absurd scan counts.
Image decodeJpeg(std::string_view bytes, int maxSide = 8192, std::uint64_t maxPixels = UINT64_MAX);

// True when the bytes start with the JPEG SOI marker.
bool looksLikeJpeg(std::string_view bytes);

}  // namespace glserve
