#include "image_decode.h"

#include <cstring>
#include <stdexcept>
#include <string_view>

#include "jpeg_codec.h"
#include "png_codec.h"

namespace glserve {

Image decodeTextureImage(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
    const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return decodePng(view, limits.maxSide, limits.maxPixels);
    if (looksLikeJpeg(view)) return decodeJpeg(view, limits.maxSide, limits.maxPixels);
    throw std::runtime_error("neither PNG nor JPEG (glserve decodes those two)");
}

ImageDecoder textureImageDecoder() { return &decodeTextureImage; }

}  // namespace glserve
