// libFuzzer target: the fast PNG encoder. Images of fuzzed size, layout and content must decode
// (libpng) to the same pixels, and the AVX2 and scalar paths must write the same bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "codec/fast_png.h"
#include "codec/png_codec.h"

namespace {

using glserve::Image;

// Reads the fuzz input as parameters first, then as pixel material.
struct Input {
    const std::uint8_t* data;
    std::size_t size, at = 0;
    std::uint8_t byte() { return at < size ? data[at++] : 0; }
    std::uint32_t u16() { return byte() | std::uint32_t{byte()} << 8; }
};

// Mostly small images: a run must take a few milliseconds under ASan, so that
// the 30 s smoke pass covers tens of thousands of inputs (with large images
// common it ran 286). Sides up to 64 (area at most 2^12) in six classes of
// eight, up to 600 (area 2^14) in one, and up to 4096 (area 2^17) only where
// a second byte also says so: one input in 64. 4096 x 4096 itself is a unit test.
int side(Input& in, int sizeClass) {
    const std::uint32_t v = in.u16();
    const std::uint32_t limit = sizeClass < 7 ? 64 : sizeClass == 7 ? 600 : 4096;
    return 1 + static_cast<int>(v % limit);
}

int maxArea(int sizeClass) { return sizeClass < 7 ? 1 << 12 : sizeClass == 7 ? 1 << 14 : 1 << 17; }

void paint(Image& image, Input& in, int mode) {
    const std::uint8_t* material = in.data + in.at;
    const std::size_t materialSize = in.size - std::min(in.at, in.size);
    const int dx = in.byte() % 9 - 4, dy = in.byte() % 9 - 4, base = in.byte();
    std::uint32_t noise = in.u16() + 1;
    for (int y = 0; y < image.height; ++y) {
        std::uint8_t* row = image.row(y).data();
        for (std::size_t i = 0; i < image.rowBytes(); ++i) {
            const int x = static_cast<int>(i) / image.channels;
            noise = noise * 1103515245u + 12345u;
            int v = 0;
            switch (mode) {
                case 0: v = materialSize ? material[(static_cast<std::size_t>(y) * image.rowBytes() + i) % materialSize] : 0; break;
                case 1: v = base + dx * x + dy * y + static_cast<int>(i % static_cast<std::size_t>(image.channels)) * 50; break;
                case 2: v = (noise >> 24) < 8 ? static_cast<int>(noise >> 16) : base; break;  // flat with sparse specks
                default: v = base + dx * (x / 8) + static_cast<int>((noise >> 28) & 3); break;  // textured blocks
            }
            row[i] = static_cast<std::uint8_t>(v);
        }
    }
}

bool samePixels(const Image& input, const Image& decoded) {
    if (decoded.width != input.width || decoded.height != input.height) return false;
    for (int y = 0; y < input.height; ++y)
        for (int x = 0; x < input.width; ++x)
            for (int c = 0; c < 4; ++c)
                if (decoded.at(x, y)[c] != (c < input.channels ? input.at(x, y)[c] : 255)) return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in{data, size};
    const std::uint8_t flags = in.byte();
    // 0-6 small, 7 medium, 8 (7 again in the next byte's low bits) large.
    const int sizeClass = (flags & 7) == 7 && (in.byte() & 7) == 7 ? 8 : flags & 7;
    const int width = side(in, sizeClass);
    const int height = 1 + (side(in, sizeClass) - 1) % std::max(1, maxArea(sizeClass) / width);
    const int channels = flags & 8 ? 4 : 3;
    const bool bottomUp = flags & 16, dropAlpha = channels == 4 && (flags & 32);
    Image image(width, height, channels);
    image.bottomUp = bottomUp;
    paint(image, in, (flags >> 6) & 3);
    if (dropAlpha)  // the caller's promise: every alpha is 255
        for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;

    std::string simd, scalar;
    glserve::encodeFastPng(image, dropAlpha, simd, {true});
    glserve::encodeFastPng(image, dropAlpha, scalar, {false});
    if (simd != scalar) __builtin_trap();
    if (!samePixels(image, glserve::decodePng(simd, 8192))) __builtin_trap();
    return 0;
}
