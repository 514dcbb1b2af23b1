// An 8-bit RGBA or RGB image in memory: what frames and textures are made of.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace glserve {

// What an image decoder may allocate: refused from the file's header, before any pixel.
struct ImageLimits {
    int maxSide = 8192;                      // texels, either side
    std::uint64_t maxPixels = UINT64_MAX;    // width * height
};

struct Image {
    int width = 0;
    int height = 0;
    int channels = 4;        // 4: RGBA, 3: RGB
    // Storage order. glReadPixels writes the bottom row first; the frame keeps
    // that order and readers (the PNG encoder included) address rows through
    // row() and at(), so a readback is never flipped in memory.
    bool bottomUp = false;
    std::vector<std::uint8_t> pixels;  // width * height * channels bytes

    Image() = default;
    Image(int w, int h, int c = 4)
        : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c) {}

    std::size_t rowBytes() const { return static_cast<std::size_t>(width) * channels; }
    // Row y counted from the top of the picture, whatever the storage order.
    std::span<std::uint8_t> row(int y) { return {pixels.data() + storedRow(y) * rowBytes(), rowBytes()}; }
    std::span<const std::uint8_t> row(int y) const { return {pixels.data() + storedRow(y) * rowBytes(), rowBytes()}; }
    const std::uint8_t* at(int x, int y) const { return row(y).data() + x * channels; }
    std::uint8_t* at(int x, int y) { return row(y).data() + x * channels; }

    // Same picture: size, channels and every row, whatever the storage order.
    friend bool operator==(const Image& a, const Image& b) {
        if (a.width != b.width || a.height != b.height || a.channels != b.channels) return false;
        for (int y = 0; y < a.height; ++y)
            if (std::memcmp(a.row(y).data(), b.row(y).data(), a.rowBytes()) != 0) return false;
        return true;
    }

private:
    std::size_t storedRow(int y) const { return static_cast<std::size_t>(bottomUp ? height - 1 - y : y); }
};

}  // namespace glserve
