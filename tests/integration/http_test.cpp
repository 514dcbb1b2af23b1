// The real `glserve serve` on loopback: routes, errors, concurrency, queue limits, connections, shutdown.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <nlohmann/json.hpp>

#include "codec/png_codec.h"
#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

// One server for the tests that do not need special flags.
class HttpTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { server_ = new ServerProcess({"--queue", "64"}); }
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

std::string describe(const httplib::Result& res) {
    if (!res) return "no response: " + httplib::to_string(res.error());
    return std::to_string(res->status) + " " + res->body.substr(0, 300);
}

void expectPng(const httplib::Result& res, int width, int height) {
    ASSERT_TRUE(res) << describe(res);
    ASSERT_EQ(res->status, 200) << describe(res);
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
    const Image image = decodePng(res->body);
    EXPECT_EQ(image.width, width);
    EXPECT_EQ(image.height, height);
}

void expectError(const httplib::Result& res, int status, const std::string& field) {
    ASSERT_TRUE(res) << describe(res);
    EXPECT_EQ(res->status, status) << describe(res);
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    const json body = json::parse(res->body);
    EXPECT_TRUE(body.contains("error")) << res->body;
    if (!field.empty()) {
        EXPECT_EQ(body.value("field", ""), field) << res->body;
    }
}

TEST_F(HttpTest, PostRenderAnswersAPngWithViewAndTiming) {
    const auto res = post({{"width", 200}, {"height", 120}, {"rotate", {{"dx", 100}, {"dy", 0}}}});
    expectPng(res, 200, 120);
    const json view = json::parse(res->get_header_value("X-View"));
    EXPECT_EQ(view["orientation"].size(), 4u);
    EXPECT_NEAR(view["orientation"][2].get<double>(), std::sin(10.0 / 2 * M_PI / 180), 1e-12);  // 10 degrees about Y
    const std::string timing = res->get_header_value("Server-Timing");
    for (const char* stage : {"queue;dur=", "render;dur=", "resolve;dur=", "readback;dur=", "encode;dur="})
        EXPECT_NE(timing.find(stage), std::string::npos) << timing;
}

TEST_F(HttpTest, GetRenderTakesTheSameFieldsAsAQuery) {
    auto client = server_->client();
    const auto get = client.Get("/render?width=96&height=64&view.yaw=30&light.position=1,2,3&texture=wood&msaa=0");
    expectPng(get, 96, 64);
    const auto same = post({{"width", 96}, {"height", 64}, {"view", {{"yaw", 30}}}, {"light", {{"position", {1, 2, 3}}}},
                            {"texture", "wood"}, {"msaa", 0}});
    ASSERT_TRUE(same);
    EXPECT_EQ(get->body, same->body) << "query and body forms must render the same frame";
}

TEST_F(HttpTest, PageScriptStylesheetHealthAndMetrics) {
    auto client = server_->client();
    const auto page = client.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
    EXPECT_NE(page->body.find("/app.js"), std::string::npos);
    EXPECT_NE(page->body.find("<noscript>"), std::string::npos);
    const auto script = client.Get("/app.js");
    ASSERT_TRUE(script);
    EXPECT_NE(script->body.find("X-View"), std::string::npos);
    const auto style = client.Get("/style.css");
    ASSERT_TRUE(style);
    EXPECT_EQ(style->status, 200);

    const auto health = client.Get("/healthz");
    ASSERT_TRUE(health);
    const json h = json::parse(health->body);
    EXPECT_EQ(h["status"], "ok");
    EXPECT_FALSE(h["gl_renderer"].get<std::string>().empty());
    EXPECT_EQ(h["workers"], 2);
    EXPECT_TRUE(h.contains("queue_depth"));

    ASSERT_TRUE(post({{"width", 32}, {"height", 32}}));
    // Requests are counted once their answer is written (the access log's
    // moment), a little after the client has it: poll briefly.
    std::string body;
    for (int i = 0; i < 100 && body.find("route=\"/render\",status=\"200\"") == std::string::npos; ++i) {
        if (i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto metrics = client.Get("/metrics");
        ASSERT_TRUE(metrics);
        body = metrics->body;
    }
    for (const char* name : {"glserve_requests_total{route=\"/render\",status=\"200\"}", "glserve_stage_seconds_bucket{stage=\"encode\"",
                             "glserve_frames_rendered_total", "glserve_queue_depth"})
        EXPECT_NE(body.find(name), std::string::npos) << name;
}

TEST_F(HttpTest, EveryErrorClassHasItsStatusAndField) {
    auto client = server_->client();
    expectError(client.Post("/render", "{\"width\": ", "application/json"), 400, "");
    expectError(post({{"widht", 3}}), 400, "widht");
    expectError(post({{"width", "wide"}}), 400, "width");
    expectError(client.Post("/render", R"({"zoom": 1e999})", "application/json"), 400, "");
    expectError(post({{"light", {{"position", {0, -1, 1e300 * 10}}}}}), 400, "light.position[2]");  // dumps as null
    expectError(post({{"material", {{"shininess", -2}}}}), 400, "material.shininess");
    expectError(post({{"view", {{"orientation", {1, 0, 0, 0}}, {"pitch", 3}}}}), 400, "view.orientation");
    expectError(post({{"view", {{"orientation", {0, 0, 0, 0}}}}}), 400, "view.orientation");
    expectError(post({{"texture", "/etc/passwd"}}), 400, "texture");
    expectError(post({{"shading", "toon"}}), 400, "shading");
    expectError(post({{"width", 4097}}), 400, "width");
    expectError(post({{"width", 4096}, {"height", 4096}}), 400, "width");  // over --max-pixels' default
    expectError(client.Get("/render?light.position=1,x,3"), 400, "light.position[1]");
    expectError(client.Post("/render", std::string(70 * 1024, ' '), "application/json"), 413, "");
    expectError(client.Get("/no/such/route"), 404, "");
    expectError(client.Delete("/render"), 405, "");
    expectError(client.Post("/healthz", "", "text/plain"), 405, "");
    // ... and the server still renders.
    expectPng(post({{"width", 16}, {"height", 16}}), 16, 16);
}

TEST_F(HttpTest, IdenticalRequestsShareAStrongETagAnd304) {
    auto client = server_->client();
    const auto first = client.Get("/render?width=64&height=64&view.yaw=12");
    expectPng(first, 64, 64);
    const std::string etag = first->get_header_value("ETag");
    ASSERT_EQ(etag.size(), 18u) << etag;  // "16 hex digits", quoted: strong
    const auto again = client.Get("/render?width=64&height=64&view.yaw=12");
    ASSERT_TRUE(again);
    EXPECT_EQ(again->get_header_value("ETag"), etag);
    EXPECT_EQ(again->body, first->body);
    const auto cached = client.Get("/render?width=64&height=64&view.yaw=12", {{"If-None-Match", "\"0\", " + etag}});
    ASSERT_TRUE(cached);
    EXPECT_EQ(cached->status, 304);
    EXPECT_TRUE(cached->body.empty());
    EXPECT_EQ(cached->get_header_value("X-View"), first->get_header_value("X-View"));
    const auto other = client.Get("/render?width=64&height=64&view.yaw=13", {{"If-None-Match", etag}});
    ASSERT_TRUE(other);
    EXPECT_EQ(other->status, 200);
    EXPECT_NE(other->get_header_value("ETag"), etag);
}

TEST_F(HttpTest, BadRequestsDoNotDisturbAConcurrentGoodOne) {
    const json good = {{"width", 128}, {"height", 128}, {"view", {{"yaw", 33}}}};
    const auto alone = post(good);
    expectPng(alone, 128, 128);
    std::atomic<bool> stop{false};
    std::vector<std::thread> attackers;
    for (int i = 0; i < 4; ++i)
        attackers.emplace_back([&, i] {
            auto client = server_->client();
            while (!stop) {
                if (i == 0) client.Post("/render", "{\"width\": [", "application/json");
                if (i == 1) client.Post("/render", R"({"view": {"orientation": [0, 0, 0, 0]}})", "application/json");
                if (i == 2) client.Post("/render", std::string(80 * 1024, '{'), "application/json");
                if (i == 3) client.Get("/render?width=99999&light.position=nan,nan,nan");
            }
        });
    for (int i = 0; i < 8; ++i) {
        const auto res = post(good);
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        EXPECT_EQ(res->body, alone->body);
    }
    stop = true;
    for (auto& t : attackers) t.join();
}

TEST_F(HttpTest, XViewFedBackReproducesTheFrameByteForByte) {
    const json first = {{"width", 160}, {"height", 160}, {"rotate", {{"dx", 37}, {"dy", -12}}}, {"pan", {{"dx", 5}, {"dy", 9}}},
                        {"zoom", -0.3}, {"view", {{"yaw", 20}, {"pitch", 10}}}};
    const auto a = post(first);
    expectPng(a, 160, 160);
    const json view = json::parse(a->get_header_value("X-View"));
    const auto b = post({{"width", 160}, {"height", 160}, {"view", view}});
    expectPng(b, 160, 160);
    EXPECT_EQ(a->body, b->body);
    EXPECT_EQ(b->get_header_value("X-View"), a->get_header_value("X-View"));
}

TEST_F(HttpTest, ConcurrentClientsEachGetTheirOwnFrame) {
    constexpr int kClients = 32;
    auto request = [](int i) {
        return json{{"width", 96}, {"height", 96}, {"view", {{"yaw", i * 11}, {"pitch", i * 3 - 40}}},
                    {"texture", i % 2 ? "wood" : "brick"}, {"msaa", i % 3 ? 0 : 4}};
    };
    std::vector<std::string> alone(kClients);
    for (int i = 0; i < kClients; ++i) {
        const auto res = post(request(i));
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        alone[i] = res->body;
    }
    std::vector<std::future<httplib::Result>> together;
    for (int i = 0; i < kClients; ++i) together.push_back(std::async(std::launch::async, [&, i] { return post(request(i)); }));
    for (int i = 0; i < kClients; ++i) {
        const auto res = together[i].get();
        ASSERT_TRUE(res && res->status == 200) << "client " << i << ": " << describe(res);
        EXPECT_EQ(res->body, alone[i]) << "client " << i << " got another client's frame";
    }
}

TEST_F(HttpTest, IdleAndSlowConnectionsDoNotStarveANewClient) {
    auto connect = [] {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<uint16_t>(server_->port()));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        return fd;
    };
    std::vector<int> sockets;
    // 16 idle keep-alive connections: one request answered, then silence.
    for (int i = 0; i < 16; ++i) {
        const int fd = connect();
        const std::string request = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
        ASSERT_EQ(::send(fd, request.data(), request.size(), 0), ssize_t(request.size()));
        char buffer[1024];
        ASSERT_GT(::recv(fd, buffer, sizeof buffer, 0), 0);
        sockets.push_back(fd);
    }
    // 16 slow clients: half a request line, then nothing.
    for (int i = 0; i < 16; ++i) {
        const int fd = connect();
        ::send(fd, "POST /render HT", 15, 0);
        sockets.push_back(fd);
    }
    const auto start = std::chrono::steady_clock::now();
    const auto res = post({{"width", 64}, {"height", 64}});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectPng(res, 64, 64);
    EXPECT_LT(seconds, 1.0) << "a new client waited " << seconds << " s behind 32 held connections";
    for (int fd : sockets) ::close(fd);
}

TEST(HttpWorkers, TwoWorkersOnLlvmpipeRenderOnTwoDisplaysAndAnswerTheSameBytes) {
    ServerProcess server({"--workers", "2"});
    const auto health = server.client().Get("/healthz");
    ASSERT_TRUE(health) << describe(health);
    const json h = json::parse(health->body);
    EXPECT_EQ(h["workers"], 2);
    if (h["gl_renderer"].get<std::string>().find("llvmpipe") != std::string::npos) {
        EXPECT_EQ(h["gl_displays"], 2) << "workers on one llvmpipe display rasterize in turn";
        EXPECT_NE(server.log().find("a rasterizer of its own"), std::string::npos) << server.log();
    }
    constexpr int kRequests = 16;
    auto request = [](int i) {
        return json{{"width", 128}, {"height", 128}, {"view", {{"yaw", i * 23}, {"pitch", i * 5 - 30}}}}.dump();
    };
    std::vector<std::string> alone(kRequests);
    for (int i = 0; i < kRequests; ++i) {
        const auto res = server.client().Post("/render", request(i), "application/json");
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        alone[static_cast<std::size_t>(i)] = res->body;
    }
    std::vector<std::future<httplib::Result>> together;
    for (int round = 0; round < 2; ++round)
        for (int i = 0; i < kRequests; ++i)
            together.push_back(std::async(std::launch::async, [&server, &request, i] {
                return server.client().Post("/render", request(i), "application/json");
            }));
    for (std::size_t k = 0; k < together.size(); ++k) {
        const auto res = together[k].get();
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        EXPECT_EQ(res->body, alone[k % kRequests]) << "request " << k % kRequests << ": the workers' frames differ";
    }
    EXPECT_EQ(server.terminate(), 0);
}

TEST(HttpQueue, AFullQueueAnswers503WithRetryAfter) {
    ServerProcess server({"--queue", "1", "--workers", "1"});
    constexpr int kBurst = 24;
    std::vector<std::future<httplib::Result>> burst;
    for (int i = 0; i < kBurst; ++i)
        burst.push_back(std::async(std::launch::async, [&server, i] {
            return server.client().Post("/render",
                                        json{{"width", 512}, {"height", 512}, {"msaa", 4}, {"view", {{"yaw", i}}}}.dump(),
                                        "application/json");
        }));
    int ok = 0, busy = 0;
    for (auto& f : burst) {
        const auto res = f.get();
        ASSERT_TRUE(res) << describe(res);
        if (res->status == 200) {
            ++ok;
            EXPECT_NO_THROW(decodePng(res->body));
        } else {
            ASSERT_EQ(res->status, 503) << describe(res);
            EXPECT_EQ(res->get_header_value("Retry-After"), "1");
            ++busy;
        }
    }
    EXPECT_GT(ok, 0);
    EXPECT_GT(busy, 0);
    EXPECT_EQ(server.terminate(), 0);
}

TEST(HttpShutdown, SigtermDuringABurstLosesNoAcceptedRequest) {
    ServerProcess server({"--queue", "64"});
    constexpr int kBurst = 16;
    std::atomic<int> sent{0};
    std::vector<std::future<httplib::Result>> burst;
    for (int i = 0; i < kBurst; ++i)
        burst.push_back(std::async(std::launch::async, [&, i] {
            auto client = server.client();
            ++sent;
            return client.Post("/render", json{{"width", 512}, {"height", 512}, {"msaa", 4}, {"view", {{"yaw", i * 7}}}}.dump(),
                               "application/json");
        }));
    while (sent < kBurst) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));  // all are on the wire and accepted
    auto stopping = std::async(std::launch::async, [&] { return server.terminate(); });
    for (int i = 0; i < kBurst; ++i) {
        const auto res = burst[i].get();
        ASSERT_TRUE(res) << "request " << i << " lost: " << describe(res);
        ASSERT_EQ(res->status, 200) << describe(res);
        EXPECT_NO_THROW(decodePng(res->body)) << "request " << i << " got a truncated PNG";
    }
    EXPECT_EQ(stopping.get(), 0) << server.log();
}

}  // namespace
}  // namespace glserve
