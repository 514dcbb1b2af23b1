// Issue 12, item 4, against the real server: what caches may do with a frame.
// GET /render answers say "public, max-age=--cache-max-age" beside the strong
// ETag (and their 304s say it too); POST answers and errors say nothing a
// shared cache could reuse.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

constexpr const char* kFrame = "/render?width=32&height=32&msaa=0&view.yaw=21";

std::string describe(const httplib::Result& res) {
    if (!res) return "no response: " + httplib::to_string(res.error());
    return std::to_string(res->status) + " " + res->body.substr(0, 300);
}

// One server with the defaults for the tests that need no flags.
class HttpCachingTest : public ::testing::Test {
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

TEST_F(HttpCachingTest, GetFramesArePublicForAnHourByDefaultBesideTheETag) {
    auto client = server_->client();
    const auto res = client.Get(kFrame);
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    EXPECT_EQ(res->get_header_value("Cache-Control"), "public, max-age=3600");
    EXPECT_EQ(res->get_header_value("ETag").size(), 18u) << "a strong ETag: 16 hex digits, quoted";
}

TEST_F(HttpCachingTest, A304CarriesTheSameCacheControlAsTheFrame) {
    auto client = server_->client();
    const auto first = client.Get(kFrame);
    ASSERT_TRUE(first && first->status == 200) << describe(first);
    const auto again = client.Get(kFrame, {{"If-None-Match", first->get_header_value("ETag")}});
    ASSERT_TRUE(again);
    ASSERT_EQ(again->status, 304) << describe(again);
    // RFC 9110 15.4.5: a 304 sends the Cache-Control the 200 would have, so
    // that a revalidated copy is fresh again for as long.
    EXPECT_EQ(again->get_header_value("Cache-Control"), "public, max-age=3600");
    EXPECT_EQ(again->get_header_value("ETag"), first->get_header_value("ETag"));
}

TEST_F(HttpCachingTest, PostFramesStayNoCache) {
    auto client = server_->client();
    const auto res = client.Post("/render", json{{"width", 32}, {"height", 32}, {"msaa", 0}}.dump(), "application/json");
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    // HTTP caches key on the URL, and a POST's request is its body.
    EXPECT_EQ(res->get_header_value("Cache-Control"), "no-cache");
    EXPECT_FALSE(res->get_header_value("ETag").empty());
}

TEST_F(HttpCachingTest, ErrorsAreNotMadeCacheable) {
    auto client = server_->client();
    const auto bad = client.Get("/render?width=32&widht=32");
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->status, 400);
    EXPECT_EQ(bad->get_header_value("Cache-Control").find("max-age"), std::string::npos)
        << bad->get_header_value("Cache-Control");
    EXPECT_EQ(bad->get_header_value("Cache-Control").find("public"), std::string::npos);
}

TEST(HttpCaching, TheMaxAgeIsTheFlags) {
    ServerProcess server({"--cache-max-age", "60"});
    const auto res = server.client().Get(kFrame);
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    EXPECT_EQ(res->get_header_value("Cache-Control"), "public, max-age=60");
}

TEST(HttpCaching, MaxAgeZeroMeansRevalidateEveryTime) {
    ServerProcess server({"--cache-max-age", "0"});
    const auto res = server.client().Get(kFrame);
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    EXPECT_EQ(res->get_header_value("Cache-Control"), "no-cache");
}

TEST(HttpCaching, ATokenMakesGetFramesPrivate) {
    // A shared cache would hand a guarded frame to clients without the token.
    ServerProcess server({"--auth-token", "cache-token", "--cache-max-age", "120"});
    const auto res = server.client().Get(kFrame, {{"Authorization", "Bearer cache-token"}});
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    EXPECT_EQ(res->get_header_value("Cache-Control"), "private, max-age=120");
}

TEST(HttpCaching, WithACorsOriginEveryAnswerVariesByOrigin) {
    // Allowed or not, the answer depends on Origin: a cache that kept the
    // answer without Access-Control-Allow-Origin must not give it to the page.
    ServerProcess server({"--cors-origin", "https://app.example"});
    auto client = server.client();
    for (const char* origin : {"https://app.example", "https://other.example"}) {
        const auto res = client.Get(kFrame, {{"Origin", origin}});
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        EXPECT_EQ(res->get_header_value("Vary"), "Origin") << origin;
    }
    const auto plain = client.Get(kFrame);
    ASSERT_TRUE(plain && plain->status == 200) << describe(plain);
    EXPECT_EQ(plain->get_header_value("Vary"), "Origin");
}

}  // namespace
}  // namespace glserve
