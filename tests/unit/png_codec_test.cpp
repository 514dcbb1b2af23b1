#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "codec/png_codec.h"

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
            const Image back = decodePng(encodePng(image, {level, filter, true, PngEngine::Libpng}));
            ASSERT_EQ(back, image) << "filter " << pngFilterName(filter) << " level " << level;
        }
    }
}

TEST(PngCodec, LibdeflateFramesDecodeWithLibpngToTheSamePixels) {
    for (const PngFilter filter : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average, PngFilter::Paeth,
                                   PngFilter::All}) {
        for (int level : {1, 6, 9}) {
            for (bool opaque : {true, false}) {
                Image image = noiseImage(41, 19, opaque);
                image.bottomUp = level == 6;  // GL's row order must come out right too
                const std::string png = encodePng(image, {level, filter, true, PngEngine::Libdeflate});
                ASSERT_EQ(decodePng(png), image) << "filter " << pngFilterName(filter) << " level " << level;
                EXPECT_EQ(static_cast<int>(png[25]), opaque ? 2 : 6);
            }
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
    for (PngEngine engine : {PngEngine::Libpng, PngEngine::Libdeflate}) {
        PngOptions keep;
        keep.engine = engine;
        keep.dropOpaqueAlpha = false;
        EXPECT_EQ(static_cast<int>(encodePng(image, keep)[25]), 6);
    }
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

TEST(PngCodec, LibpngWarningsReachTheSink) {
    // An ancillary chunk (tEXt) with a wrong CRC right after IHDR: libpng
    // discards it with a warning, and the image still decodes.
    const Image image = noiseImage(8, 8, true);
    std::string png = encodePng(image);
    const std::string text = "a\0b";
    std::string chunk = {0, 0, 0, static_cast<char>(text.size())};
    chunk += "tEXt" + text + std::string(4, '\0');  // CRC 0: wrong
    png.insert(8 + 25, chunk);                      // signature, then IHDR (4 + 4 + 13 + 4 bytes)

    std::vector<std::string> warnings;
    const PngWarningSink previous = setPngWarningSink([&](std::string_view w) { warnings.emplace_back(w); });
    const Image back = decodePng(png);
    setPngWarningSink(previous);
    EXPECT_EQ(back, image);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("tEXt: CRC error"), std::string::npos) << warnings[0];
}

}  // namespace
}  // namespace glserve
