// libFuzzer target: the PNG decoder (textures, tests). What decodes must
// encode and decode back to the same pixels.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "codec/png_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const glserve::Image image = glserve::decodePng(std::string_view(reinterpret_cast<const char*>(data), size), 512);
        if (image.pixels.size() != image.rowBytes() * static_cast<std::size_t>(image.height)) __builtin_trap();
        if (!(glserve::decodePng(glserve::encodePng(image)) == image)) __builtin_trap();
    } catch (const glserve::PngError&) {
    }
    return 0;
}
