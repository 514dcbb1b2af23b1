// An 8-bit RGBA or RGB image in memory, rows top to bottom: what frames and textures are made of.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace glserve {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 4;  // 4: RGBA, 3: RGB
    std::vector<std::uint8_t> pixels;  // width * height * channels bytes, row 0 at the top

    Image() = default;
    Image(int w, int h, int c = 4)
        : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c) {}

    std::size_t rowBytes() const { return static_cast<std::size_t>(width) * channels; }
    std::span<std::uint8_t> row(int y) { return {pixels.data() + y * rowBytes(), rowBytes()}; }
    std::span<const std::uint8_t> row(int y) const { return {pixels.data() + y * rowBytes(), rowBytes()}; }
    const std::uint8_t* at(int x, int y) const { return pixels.data() + y * rowBytes() + x * channels; }
    std::uint8_t* at(int x, int y) { return pixels.data() + y * rowBytes() + x * channels; }

    friend bool operator==(const Image&, const Image&) = default;
};

}  // namespace glserve
