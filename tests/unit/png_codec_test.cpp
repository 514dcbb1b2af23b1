#include <gtest/gtest.h>

#include <random>

#include "png_codec.h"

namespace glserve {
namespace {

Image noiseImage(int w, int h, bool opaque) {
    Image image(w, h, 4);
    std::mt19937 rng(1);
    for (auto& b : image.pixels) b = static_cast<std::uint8_t>(rng());
    if (opaque)
        for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;
    return image;
}

TEST(PngCodec, EncodeThenDecodeGivesTheSamePixels) {
    for (const PngFilter filter : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average, PngFilter::Paeth,
                                   PngFilter::All}) {
        for (int level : {0, 1, 6, 9}) {
            const Image image = noiseImage(37, 23, true);
            const Image back = decodePng(encodePng(image, {level, filter, true}));
            ASSERT_EQ(back, image) << "filter " << pngFilterName(filter) << " level " << level;
        }
    }
}

TEST(PngCodec, KeepsTranslucentAlpha) {
    const Image image = noiseImage(16, 16, false);
    EXPECT_EQ(decodePng(encodePng(image)), image);
}

TEST(PngCodec, WritesRgbWhenAlphaIsOpaque) {
    const Image image = noiseImage(8, 8, true);
    const std::string png = encodePng(image);
    // IHDR's color type byte sits at offset 25: 2 = RGB, 6 = RGBA.
    EXPECT_EQ(static_cast<int>(png[25]), 2);
    PngOptions keep;
    keep.dropOpaqueAlpha = false;
    EXPECT_EQ(static_cast<int>(encodePng(image, keep)[25]), 6);
}

TEST(PngCodec, RejectsWhatIsNotAPng) {
    EXPECT_THROW(decodePng("not a png at all"), PngError);
    const std::string png = encodePng(noiseImage(8, 8, true));
    EXPECT_THROW(decodePng(png.substr(0, png.size() / 2)), PngError);
}

TEST(PngCodec, RejectsImagesLargerThanTheLimit) {
    const std::string png = encodePng(noiseImage(64, 8, true));
    EXPECT_THROW(decodePng(png, 32), PngError);
}

TEST(PngCodec, ParsesFilterNames) {
    EXPECT_EQ(parsePngFilter("paeth"), PngFilter::Paeth);
    EXPECT_EQ(parsePngFilter("all"), PngFilter::All);
    EXPECT_FALSE(parsePngFilter("fast"));
}

}  // namespace
}  // namespace glserve
