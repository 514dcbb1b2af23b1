// The fast PNG encoder: libpng decodes every image it writes to the same pixels; SIMD == scalar bytes.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <random>
#include <string>

#include "codec/fast_png.h"
#include "codec/png_checksum.h"
#include "codec/png_codec.h"
#include "codec/png_huffman.h"

namespace glserve {
namespace {

enum class Content { Random, Smooth, Flat, Rendered };

std::uint8_t clampByte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); }

// A frame-like picture: flat background, a shaded textured quad with a
// highlight and a little dither noise (what a rendered house looks like to a filter).
void paint(Image& image, Content content, std::uint32_t seed) {
    std::mt19937 rng(seed);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            std::uint8_t* p = image.at(x, y);
            for (int c = 0; c < image.channels; ++c) {
                double v = 0;
                switch (content) {
                    case Content::Random: v = static_cast<double>(rng() & 255); break;
                    case Content::Smooth: v = 255.0 * (x + 2 * y + 40 * c) / (image.width + 2 * image.height + 80); break;
                    case Content::Flat: v = 30 + 40 * c; break;
                    case Content::Rendered: {
                        const bool inside = x > image.width / 5 && x < 4 * image.width / 5 && y > image.height / 4 && y < 7 * image.height / 8;
                        if (!inside) {
                            v = c == 2 ? 38 : 25;
                            break;
                        }
                        const double brick = ((x / 8 + (y / 4) % 2 * 4) % 16 == 0 || y % 4 == 0) ? 0.6 : 1.0;
                        const double light = 0.3 + 0.7 * std::exp(-std::hypot(x - image.width / 2.0, y - image.height / 2.0) / (image.width + 1.0) * 3);
                        v = (c == 0 ? 200 : c == 1 ? 90 : 60) * brick * light + static_cast<double>(rng() % 3);
                        break;
                    }
                }
                p[c] = c == 3 ? 255 : clampByte(v);
            }
        }
}

Image makeImage(int w, int h, int channels, Content content, bool bottomUp, std::uint32_t seed = 7) {
    Image image(w, h, channels);
    image.bottomUp = bottomUp;
    paint(image, content, seed);
    return image;
}

// The decoded RGBA picture equals the input (RGB inputs come back with alpha 255).
void expectSamePixels(const Image& input, const Image& decoded) {
    ASSERT_EQ(decoded.width, input.width);
    ASSERT_EQ(decoded.height, input.height);
    for (int y = 0; y < input.height; ++y)
        for (int x = 0; x < input.width; ++x)
            for (int c = 0; c < 4; ++c) {
                const int want = c < input.channels ? input.at(x, y)[c] : 255;
                ASSERT_EQ(decoded.at(x, y)[c], want) << "pixel " << x << "," << y << " channel " << c;
            }
}

// Encodes with both code paths, checks they agree byte for byte and that libpng reads the pixels back.
std::string roundTrip(const Image& image, bool dropAlpha) {
    std::string simd, scalar;
    encodeFastPng(image, dropAlpha, simd, {true});
    encodeFastPng(image, dropAlpha, scalar, {false});
    EXPECT_EQ(simd, scalar) << "AVX2 and scalar bytes differ";
    expectSamePixels(image, decodePng(simd));
    return simd;
}

struct Size {
    int w, h;
};

TEST(FastPng, RoundTripsEverySizeContentAndLayout) {
    const Size sizes[] = {{1, 1}, {1, 37}, {37, 1}, {2, 2}, {3, 5}, {17, 9}, {31, 33}, {33, 31}, {64, 64}, {255, 3}, {129, 70}};
    for (const Size s : sizes)
        for (int channels : {3, 4})
            for (Content content : {Content::Random, Content::Smooth, Content::Flat, Content::Rendered})
                for (bool bottomUp : {false, true}) {
                    SCOPED_TRACE(testing::Message() << s.w << "x" << s.h << " channels " << channels << " content "
                                                    << static_cast<int>(content) << " bottomUp " << bottomUp);
                    const Image image = makeImage(s.w, s.h, channels, content, bottomUp);
                    roundTrip(image, false);
                    if (channels == 4) {
                        const std::string rgb = roundTrip(image, true);
                        EXPECT_EQ(static_cast<int>(rgb[25]), 2);  // IHDR color type: RGB
                    }
                }
}

TEST(FastPng, RoundTrips4096WideRows) {
    for (Content content : {Content::Random, Content::Rendered, Content::Smooth}) {
        roundTrip(makeImage(4096, 6, 4, content, true), true);
        roundTrip(makeImage(4096, 5, 3, content, false), false);
    }
}

TEST(FastPng, RoundTripsTheLargestFrame) {
    roundTrip(makeImage(4096, 4096, 4, Content::Rendered, true), true);
}

TEST(FastPng, KeepsTranslucentAlpha) {
    Image image = makeImage(45, 23, 4, Content::Rendered, true);
    std::mt19937 rng(3);
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = static_cast<std::uint8_t>(rng());
    const std::string png = roundTrip(image, false);
    EXPECT_EQ(static_cast<int>(png[25]), 6);
}

TEST(FastPng, LongZeroRunsAndRowsOfOneValue) {
    // Runs longer than a match (258) and of every length near the limits.
    for (int w : {85, 86, 87, 88, 259, 260, 261, 262, 600, 1000})
        roundTrip(makeImage(w, 4, 3, Content::Flat, false), false);
    Image black(300, 7, 4);
    for (std::size_t i = 3; i < black.pixels.size(); i += 4) black.pixels[i] = 255;
    roundTrip(black, true);
    roundTrip(black, false);
}

TEST(FastPng, RenderedFramesCompressWell) {
    const Image image = makeImage(512, 512, 4, Content::Rendered, true);
    const std::string fast = roundTrip(image, true);
    PngOptions o;
    o.engine = PngEngine::Libdeflate;
    const std::string libdeflate = encodePng(image, o);
    EXPECT_LT(fast.size(), libdeflate.size() * 13 / 10) << "fast " << fast.size() << " libdeflate " << libdeflate.size();
}

TEST(FastPng, IsTheDefaultEngineForDefaultOptionsOnly) {
    const Image image = makeImage(40, 30, 4, Content::Rendered, true);
    std::string fast;
    encodeFastPng(image, true, fast);
    EXPECT_EQ(encodePng(image), fast);
    PngOptions paeth;
    paeth.filter = PngFilter::Paeth;  // an explicit zlib setting: the libdeflate path
    PngOptions asLibdeflate = paeth;
    asLibdeflate.engine = PngEngine::Libdeflate;
    EXPECT_EQ(encodePng(image, paeth), encodePng(image, asLibdeflate));
    PngOptions stored;
    stored.level = 0;
    expectSamePixels(image, decodePng(encodePng(image, stored)));
    EXPECT_EQ(parsePngEngine("fast"), PngEngine::Fast);
    EXPECT_EQ(pngEngineName(PngEngine::Fast), "fast");
}

TEST(FastPng, ReusesTheCallersBuffer) {
    std::string out(1 << 20, 'x');
    const Image image = makeImage(20, 10, 3, Content::Smooth, false);
    encodeFastPng(image, false, out);
    expectSamePixels(image, decodePng(out));
}

TEST(FastPng, ChecksumsMatchZlib) {
    std::mt19937 rng(5);
    for (std::size_t n : {0, 1, 3, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 129, 1000, 5551, 5552, 5553, 70000, 1 << 20}) {
        std::vector<std::uint8_t> data(n);
        for (auto& b : data) b = static_cast<std::uint8_t>(n == 70000 ? 255 : rng());
        const auto zAdler = static_cast<std::uint32_t>(::adler32(1, data.data(), static_cast<uInt>(n)));
        const auto zCrc = static_cast<std::uint32_t>(::crc32(0, data.data(), static_cast<uInt>(n)));
        for (bool simd : {true, false}) {
            EXPECT_EQ(glserve::adler32(1, data.data(), n, simd), zAdler) << n;
            EXPECT_EQ(glserve::crc32(0, data.data(), n, simd), zCrc) << n;
            const std::size_t half = n / 3;
            EXPECT_EQ(glserve::crc32(glserve::crc32(0, data.data(), half, simd), data.data() + half, n - half, simd), zCrc);
            EXPECT_EQ(glserve::adler32(glserve::adler32(1, data.data(), half, simd), data.data() + half, n - half, simd), zAdler);
        }
    }
}

TEST(FastPng, CodeLengthsAreCompleteAndLimited) {
    std::mt19937 rng(9);
    for (int trial = 0; trial < 50; ++trial) {
        std::array<std::uint64_t, kLitLenSymbols> counts{};
        for (auto& c : counts) c = trial % 2 ? rng() % 3 : (std::uint64_t{1} << (rng() % 40));
        const LitLenCode code = buildLitLenCode(counts);
        std::uint64_t kraft = 0;
        for (int s = 0; s < kLitLenSymbols; ++s) {
            ASSERT_GE(code.length[static_cast<std::size_t>(s)], 1);
            ASSERT_LE(code.length[static_cast<std::size_t>(s)], 15);
            kraft += std::uint64_t{1} << (15 - code.length[static_cast<std::size_t>(s)]);
        }
        EXPECT_EQ(kraft, std::uint64_t{1} << 15);
        for (int b = 16; b < 240; ++b) EXPECT_EQ(code.length[static_cast<std::size_t>(b)], code.groupLength[static_cast<std::size_t>(b / 16)]);
    }
}

}  // namespace
}  // namespace glserve
