// JPEG frames decoded back: the encoder's options, row order and errors.
#include <gtest/gtest.h>

#include <cmath>

#include "codec/jpeg_codec.h"

namespace glserve {
namespace {

// A smooth frame (JPEG's good case): two gradients and a disc.
Image smoothImage(int w, int h, bool bottomUp) {
    Image image(w, h, 4);
    image.bottomUp = bottomUp;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.at(x, y);
            const bool disc = (x - w / 2) * (x - w / 2) + (y - h / 2) * (y - h / 2) < (w / 4) * (w / 4);
            p[0] = static_cast<std::uint8_t>(255 * x / (w - 1));
            p[1] = static_cast<std::uint8_t>(255 * y / (h - 1));
            p[2] = disc ? 200 : 40;
            p[3] = 255;
        }
    return image;
}

double psnr(const Image& a, const Image& b) {
    double sum = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = double(a.at(x, y)[c]) - double(b.at(x, y)[c]);
                sum += d * d;
            }
    const double mse = sum / (3.0 * a.width * a.height);
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

TEST(JpegCodec, RoundTripIsCloseAtQuality85) {
    const Image image = smoothImage(128, 96, false);
    const std::string bytes = encodeJpeg(image, {.quality = 85});
    ASSERT_TRUE(looksLikeJpeg(bytes));
    const Image decoded = decodeJpeg(bytes);
    ASSERT_EQ(decoded.width, 128);
    ASSERT_EQ(decoded.height, 96);
    // 4:2:0 halves the blue disc's sharp edge: about 32.5 dB here; a
    // flipped or shifted decode would be far below 20.
    EXPECT_GT(psnr(image, decoded), 30.0);
    const Image full = decodeJpeg(encodeJpeg(image, {.quality = 85, .subsampling = ChromaSubsampling::S444}));
    EXPECT_GT(psnr(image, full), psnr(image, decoded));
}

TEST(JpegCodec, BottomUpRowsEncodeTheSamePicture) {
    const Image topDown = smoothImage(64, 48, false);
    const Image bottomUp = smoothImage(64, 48, true);
    EXPECT_EQ(encodeJpeg(topDown), encodeJpeg(bottomUp));
}

TEST(JpegCodec, QualityAndSubsamplingTradeBytes) {
    const Image image = smoothImage(256, 256, false);
    const auto low = encodeJpeg(image, {.quality = 50}).size();
    const auto high = encodeJpeg(image, {.quality = 95}).size();
    const auto full = encodeJpeg(image, {.quality = 95, .subsampling = ChromaSubsampling::S444}).size();
    EXPECT_LT(low, high);
    EXPECT_LT(high, full);
    EXPECT_GT(psnr(image, decodeJpeg(encodeJpeg(image, {.quality = 95}))),
              psnr(image, decodeJpeg(encodeJpeg(image, {.quality = 50}))));
}

TEST(JpegCodec, RejectsQualityOutsideOneToHundred) {
    const Image image = smoothImage(8, 8, false);
    EXPECT_THROW(encodeJpeg(image, {.quality = 0}), JpegError);
    EXPECT_THROW(encodeJpeg(image, {.quality = 101}), JpegError);
}

TEST(JpegCodec, DecodeRefusesGarbageTruncationAndOversize) {
    EXPECT_THROW(decodeJpeg("not a jpeg"), JpegError);
    const std::string bytes = encodeJpeg(smoothImage(64, 64, false));
    EXPECT_THROW(decodeJpeg(std::string_view(bytes).substr(0, 20)), JpegError);
    EXPECT_THROW(decodeJpeg(bytes, 32), JpegError);
}

TEST(JpegCodec, SubsamplingNamesRoundTrip) {
    EXPECT_EQ(parseChromaSubsampling("420"), ChromaSubsampling::S420);
    EXPECT_EQ(parseChromaSubsampling("444"), ChromaSubsampling::S444);
    EXPECT_FALSE(parseChromaSubsampling("422"));
    EXPECT_EQ(chromaSubsamplingName(ChromaSubsampling::S444), "444");
}

}  // namespace
}  // namespace glserve
