// libFuzzer target: the fast PNG encoder. Images of fuzzed size, layout and content must decode
// (libpng) to the same pixels, and the AVX2 and scalar paths must write the same bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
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

// Mostly tiny images: a run must take well under a millisecond under ASan
// (the scalar path costs about 0.35 us a pixel there), so that the 30 s smoke
// pass covers tens of thousands of inputs (with large images common it ran
// 286). Each class is one in eight of the one before: sides up to 16 (the
// row and run logic's edges are all within 16 pixels), then up to 64 (area
// 2^11), up to 600 (area 2^13), and one input in 512 up to 4096 wide (area
// 2^15: rows of every width, a few of them). 4096 x 4096 itself is a unit test.
constexpr std::uint32_t kSideLimit[] = {16, 64, 600, 4096};
constexpr int kMaxArea[] = {1 << 8, 1 << 11, 1 << 13, 1 << 15};

int side(Input& in, int sizeClass) { return 1 + static_cast<int>(in.u16() % kSideLimit[sizeClass]); }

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

// Row by row through raw pointers: per-channel Image::at calls were a third of a run.
bool samePixels(const Image& input, const Image& decoded) {
    if (decoded.width != input.width || decoded.height != input.height) return false;
    for (int y = 0; y < input.height; ++y) {
        const std::uint8_t* in = input.row(y).data();
        const std::uint8_t* out = decoded.row(y).data();
        if (input.channels == 4) {
            if (std::memcmp(in, out, input.rowBytes()) != 0) return false;
            continue;
        }
        for (int x = 0; x < input.width; ++x, in += 3, out += 4)
            if (in[0] != out[0] || in[1] != out[1] || in[2] != out[2] || out[3] != 255) return false;
    }
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in{data, size};
    const std::uint8_t flags = in.byte();
    int sizeClass = 0;  // a larger class where the low bits of this byte, then of the next ones, are all 7
    for (std::uint8_t bits = flags; sizeClass < 3 && (bits & 7) == 7; bits = in.byte()) ++sizeClass;
    const int width = side(in, sizeClass);
    const int height = 1 + (side(in, sizeClass) - 1) % std::max(1, kMaxArea[sizeClass] / width);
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
