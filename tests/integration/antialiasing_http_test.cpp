// Issue 12, item 3, against the real server: `aa` picks the anti-aliasing per request, in the body or the query.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "codec/png_codec.h"
#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

std::string describe(const httplib::Result& res) {
    if (!res) return "no response: " + httplib::to_string(res.error());
    return std::to_string(res->status) + " " + res->body.substr(0, 300);
}

class HttpAntialiasingTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { server_ = new ServerProcess(); }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    static inline ServerProcess* server_ = nullptr;
};

TEST_F(HttpAntialiasingTest, EveryMethodRendersAFrameOfItsOwn) {
    auto client = server_->client();
    std::map<std::string, std::string> body;
    std::set<std::string> etags;
    for (const char* aa : {"none", "msaa2", "msaa4", "msaa4-shader", "fxaa", "ssaa2", "gpaa"}) {
        const auto res = client.Get(std::string("/render?width=96&height=64&view.yaw=30&view.pitch=20&aa=") + aa);
        ASSERT_TRUE(res && res->status == 200) << aa << ": " << describe(res);
        const Image frame = decodePng(res->body);
        EXPECT_EQ(frame.width, 96) << aa;
        EXPECT_EQ(frame.height, 64) << aa;
        etags.insert(res->get_header_value("ETag"));
        body[aa] = res->body;
    }
    EXPECT_EQ(etags.size(), 7u) << "each method is its own frame to a cache";
    // The bytes of the four kinds differ. (msaa2 may be msaa4's where GL
    // rounds 2 samples up to 4, as llvmpipe does, and the shader resolve may
    // equal the blit's to the bit: the same samples, the same mean.)
    const char* kinds[] = {"none", "msaa4", "fxaa", "ssaa2", "gpaa"};
    for (const char* a : kinds)
        for (const char* b : kinds)
            if (std::string(a) < b) {
                EXPECT_NE(body[a], body[b]) << a << " and " << b << " gave the same bytes";
            }
}

TEST_F(HttpAntialiasingTest, XAntialiasingSaysTheSamplesGlGave) {
    auto client = server_->client();
    const auto res = client.Get("/render?width=32&height=32&aa=msaa2");
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    const std::string drawn = res->get_header_value("X-Antialiasing");
    ASSERT_EQ(drawn.rfind("msaa", 0), 0u) << drawn;
    EXPECT_GE(std::stoi(drawn.substr(4)), 2) << drawn;
    const auto health = client.Get("/healthz");
    ASSERT_TRUE(health);
    // llvmpipe allocates 4 samples when 2 are asked: the header says 4.
    if (health->body.find("llvmpipe") != std::string::npos) {
        EXPECT_EQ(drawn, "msaa4");
    }
}

TEST_F(HttpAntialiasingTest, AaInTheBodyIsTheQuerysAa) {
    auto client = server_->client();
    const auto get = client.Get("/render?width=64&height=64&aa=fxaa");
    const auto post = client.Post("/render", json{{"width", 64}, {"height", 64}, {"aa", "fxaa"}}.dump(), "application/json");
    ASSERT_TRUE(get && get->status == 200) << describe(get);
    ASSERT_TRUE(post && post->status == 200) << describe(post);
    EXPECT_EQ(get->body, post->body);
    EXPECT_EQ(get->get_header_value("ETag"), post->get_header_value("ETag"));
}

// The default, auto, draws the house with gpaa (bench/results/antialiasing.md's
// pick): the same bytes as asking for it, and X-Antialiasing says so; `msaa`
// alone still means blit-resolved MSAA.
TEST_F(HttpAntialiasingTest, TheDefaultFrameOfTheHouseIsTheGpaaFrame) {
    auto client = server_->client();
    const auto plain = client.Get("/render?width=96&height=64&view.yaw=30");
    const auto gpaa = client.Get("/render?width=96&height=64&view.yaw=30&aa=gpaa");
    const auto msaa4 = client.Get("/render?width=96&height=64&view.yaw=30&msaa=4");
    const auto aaMsaa4 = client.Get("/render?width=96&height=64&view.yaw=30&aa=msaa4");
    for (const auto* res : {&plain, &gpaa, &msaa4, &aaMsaa4}) ASSERT_TRUE(*res && (*res)->status == 200) << describe(*res);
    EXPECT_EQ(plain->body, gpaa->body);
    EXPECT_EQ(plain->get_header_value("X-Antialiasing"), "gpaa");
    EXPECT_EQ(msaa4->get_header_value("X-Antialiasing"), "msaa4");
    EXPECT_NE(plain->body, msaa4->body);
    EXPECT_EQ(msaa4->body, aaMsaa4->body);
}

TEST_F(HttpAntialiasingTest, BadChoicesAre400NamingAa) {
    auto client = server_->client();
    for (const char* query : {"aa=msaa16", "aa=fxaa&msaa=0", "aa=4"}) {
        const auto res = client.Get(std::string("/render?width=32&height=32&") + query);
        ASSERT_TRUE(res) << query;
        EXPECT_EQ(res->status, 400) << query << ": " << describe(res);
        EXPECT_EQ(json::parse(res->body).value("field", ""), "aa") << res->body;
    }
}

}  // namespace
}  // namespace glserve
