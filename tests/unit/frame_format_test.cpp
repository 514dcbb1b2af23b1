// The request's frame format (PNG or JPEG): schema, bytes and media type, and the ETag.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "codec/png_codec.h"
#include "server/api_json.h"
#include "server/frame_encoding.h"
#include "server/frame_etag.h"

namespace glserve {
namespace {

std::string errorField(const std::string& body) {
    try {
        parseRenderRequest(body, {});
    } catch (const RequestError& e) {
        return e.field.empty() ? "(whole body)" : e.field;
    }
    return "(accepted)";
}

Image flatFrame() {
    Image image(32, 16, 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = i % 4 == 3 ? 255 : 90;
    return image;
}

TEST(FrameFormat, PngIsTheDefault) {
    const RenderRequest r = parseRenderRequest("{}", {});
    EXPECT_EQ(r.format, FrameFormat::Png);
    EXPECT_EQ(encodeFrame(flatFrame(), r).contentType, "image/png");
}

TEST(FrameFormat, JpegWithQualityAndSubsampling) {
    const RenderRequest r = parseRenderRequest(R"({"format": "jpeg", "quality": 70, "subsampling": "444"})", {});
    EXPECT_EQ(r.format, FrameFormat::Jpeg);
    EXPECT_EQ(r.jpeg.quality, 70);
    EXPECT_EQ(r.jpeg.subsampling, ChromaSubsampling::S444);
    const EncodedFrame frame = encodeFrame(flatFrame(), r);
    EXPECT_EQ(frame.contentType, "image/jpeg");
    const Image decoded = decodeJpeg(frame.bytes);
    EXPECT_EQ(decoded.width, 32);
    EXPECT_NEAR(decoded.at(5, 5)[0], 90, 2);
}

TEST(FrameFormat, JpegDefaultsToQuality85And420) {
    const RenderRequest r = parseRenderRequest(R"({"format": "jpeg"})", {});
    EXPECT_EQ(r.jpeg.quality, 85);
    EXPECT_EQ(r.jpeg.subsampling, ChromaSubsampling::S420);
}

TEST(FrameFormat, QueryParametersReachTheSameFields) {
    const RenderRequest r = renderRequestFromJson(
        jsonFromQuery({{"format", "jpeg"}, {"quality", "50"}, {"subsampling", "444"}}), {});
    EXPECT_EQ(r.jpeg.quality, 50);
    EXPECT_EQ(r.jpeg.subsampling, ChromaSubsampling::S444);
}

TEST(FrameFormat, BadValuesNameTheirField) {
    EXPECT_EQ(errorField(R"({"format": "webp"})"), "format");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "quality": 0})"), "quality");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "quality": 101})"), "quality");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "quality": 85.5})"), "quality");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "subsampling": "422"})"), "subsampling");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "subsampling": 420.5})"), "subsampling");
    // Options of the other format are a mistake, not something to ignore.
    EXPECT_EQ(errorField(R"({"quality": 80})"), "quality");
    EXPECT_EQ(errorField(R"({"format": "jpeg", "png": {"level": 3}})"), "png");
}

TEST(FrameFormat, TheETagTellsFormatsAndQualitiesApart) {
    const View view;
    const auto tag = [&](const char* body) { return frameETag(parseRenderRequest(body, {}), view, "gl", 0); };
    EXPECT_NE(tag("{}"), tag(R"({"format": "jpeg"})"));
    EXPECT_NE(tag(R"({"format": "jpeg", "quality": 70})"), tag(R"({"format": "jpeg", "quality": 71})"));
    EXPECT_NE(tag(R"({"format": "jpeg"})"), tag(R"({"format": "jpeg", "subsampling": "444"})"));
    EXPECT_EQ(tag(R"({"format": "jpeg"})"), tag(R"({"format": "jpeg", "quality": 85})"));
}

}  // namespace
}  // namespace glserve
