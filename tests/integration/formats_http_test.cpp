// Frame formats over HTTP: JPEG answers with its media type, decodes close to the PNG, and bad values are 400.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "codec/jpeg_codec.h"
#include "codec/png_codec.h"
#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

class HttpFormatsTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { server_ = new ServerProcess(); }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    static httplib::Result post(const json& body) {
        return server_->client().Post("/render", body.dump(), "application/json");
    }
    static inline ServerProcess* server_ = nullptr;
};

double psnr(const Image& a, const Image& b) {
    double sum = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = double(a.at(x, y)[c]) - double(b.at(x, y)[c]);
                sum += d * d;
            }
    return 10.0 * std::log10(255.0 * 255.0 / (sum / (3.0 * a.width * a.height)));
}

TEST_F(HttpFormatsTest, JpegIsAnsweredAsImageJpegCloseToThePng) {
    const json view = {{"yaw", 30}, {"pitch", 15}};
    auto png = post({{"width", 256}, {"height", 256}, {"view", view}});
    auto jpeg = post({{"width", 256}, {"height", 256}, {"view", view}, {"format", "jpeg"}, {"quality", 90}});
    ASSERT_TRUE(png && jpeg);
    ASSERT_EQ(jpeg->status, 200) << jpeg->body.substr(0, 200);
    EXPECT_EQ(jpeg->get_header_value("Content-Type"), "image/jpeg");
    EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
    EXPECT_NE(jpeg->get_header_value("ETag"), png->get_header_value("ETag"));
    EXPECT_EQ(jpeg->get_header_value("X-View"), png->get_header_value("X-View"));
    const Image exact = decodePng(png->body);
    const Image lossy = decodeJpeg(jpeg->body);
    ASSERT_EQ(lossy.width, 256);
    ASSERT_EQ(lossy.height, 256);
    // Brick texture at quality 90, 4:2:0: about 30 dB; a flipped frame would be near 10.
    EXPECT_GT(psnr(exact, lossy), 25.0);
    EXPECT_LT(jpeg->body.size(), png->body.size());
}

TEST_F(HttpFormatsTest, QueryFormReachesTheSameFields) {
    auto res = server_->client().Get("/render?width=64&height=64&format=jpeg&quality=50&subsampling=444");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/jpeg");
    EXPECT_EQ(decodeJpeg(res->body).width, 64);
}

TEST_F(HttpFormatsTest, BadFormatValuesAre400NamingTheField) {
    for (const auto& [body, field] : std::vector<std::pair<json, std::string>>{
             {{{"format", "gif"}}, "format"},
             {{{"format", "jpeg"}, {"quality", 0}}, "quality"},
             {{{"format", "jpeg"}, {"subsampling", "411"}}, "subsampling"},
             {{{"quality", 80}}, "quality"}}) {
        auto res = post(body);
        ASSERT_TRUE(res);
        EXPECT_EQ(res->status, 400) << body.dump();
        EXPECT_EQ(json::parse(res->body).value("field", ""), field) << res->body;
    }
}

}  // namespace
}  // namespace glserve
