// Hostile clients, injected faults and access control against the real server.
// Every test also makes a normal request meanwhile and checks its PNG.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <future>
#include <thread>

#include <nlohmann/json.hpp>

#include "codec/png_codec.h"
#include "raw_client.h"
#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;
using Clock = std::chrono::steady_clock;

const std::string kNormal = R"({"width": 96, "height": 96, "view": {"yaw": 21, "pitch": 9}})";

std::string describe(const httplib::Result& res) {
    if (!res) return "no response: " + httplib::to_string(res.error());
    return std::to_string(res->status) + " " + res->body.substr(0, 200);
}

class HostileTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        server_ = new ServerProcess(
            {"--read-timeout-ms", "500", "--keep-alive-s", "1", "--http-threads", "128", "--max-connections", "1024"});
        const auto res = server_->client().Post("/render", kNormal, "application/json");
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        normalPng_ = res->body;
    }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    // The normal request, made while the hostile one is under way.
    static void expectNormalServed(std::chrono::seconds within = std::chrono::seconds(2)) {
        const auto start = Clock::now();
        auto client = server_->client();
        client.set_connection_timeout(std::chrono::seconds(within));
        const auto res = client.Post("/render", kNormal, "application/json");
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        EXPECT_EQ(res->body, normalPng_) << "the normal request's frame changed";
        EXPECT_LT(Clock::now() - start, within) << "the normal request waited too long";
    }
    static inline ServerProcess* server_ = nullptr;
    static inline std::string normalPng_;
};

TEST_F(HostileTest, AClientSendingAByteASecondIsDisconnected) {
    auto slow = std::async(std::launch::async, [] {
        const int fd = testing::connectLoopback(server_->port());
        const std::string request = "POST /render HTTP/1.1\r\nHost: x\r\n";
        const auto start = Clock::now();
        bool closed = false;
        for (char c : request) {
            if (::send(fd, &c, 1, MSG_NOSIGNAL) < 0) {
                closed = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::seconds(1));
            char probe;
            if (::recv(fd, &probe, 1, MSG_DONTWAIT) == 0) {
                closed = true;
                break;
            }
        }
        ::close(fd);
        return std::make_pair(closed, Clock::now() - start);
    });
    expectNormalServed();
    const auto [closed, after] = slow.get();
    EXPECT_TRUE(closed) << "the server waited on a client sending a byte a second";
    EXPECT_LT(after, std::chrono::seconds(4));
}

TEST_F(HostileTest, HeadersOverTheLimitAreRefused) {
    auto big = std::async(std::launch::async, [] {
        return testing::exchange(server_->port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(100 * 1024, 'a') + "\r\n\r\n",
                                 std::chrono::milliseconds(5000))
            .bytes;
    });
    expectNormalServed();
    const std::string reply = big.get();
    ASSERT_EQ(reply.rfind("HTTP/1.1 431 ", 0), 0u) << "want 431 Request Header Fields Too Large, got: " << reply.substr(0, 100);
    EXPECT_NE(reply.find("\"error\""), std::string::npos) << reply.substr(0, 300);
}

TEST_F(HostileTest, ABodyOverTheLimitIs413) {
    const auto res = server_->client().Post("/render", std::string(65 * 1024, '['), "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 413);
    expectNormalServed();
}

TEST_F(HostileTest, TenThousandDigitNumbers) {
    // Out of double's range, or of the field's: 400.
    for (const std::string& number : {std::string(10000, '9'), "1" + std::string(9999, '0') + "e-9990", "-" + std::string(9999, '7')}) {
        const auto res = server_->client().Post("/render", R"({"zoom": )" + number + "}", "application/json");
        ASSERT_TRUE(res) << describe(res);
        EXPECT_EQ(res->status, 400) << describe(res);
    }
    // 0.1111... with 10,000 digits is a fine zoom: a frame.
    const auto fine = server_->client().Post("/render", R"({"width": 32, "height": 32, "zoom": 0.)" + std::string(10000, '1') + "}",
                                             "application/json");
    ASSERT_TRUE(fine) << describe(fine);
    EXPECT_EQ(fine->status, 200);
    EXPECT_NO_THROW(decodePng(fine->body));
    // In a query, 10,000 digits overflow the request line: 414.
    const auto query = server_->client().Get("/render?zoom=" + std::string(10000, '9'));
    ASSERT_TRUE(query);
    EXPECT_EQ(query->status, 414) << describe(query);
    expectNormalServed();
}

TEST_F(HostileTest, JsonNestedTenThousandDeepIs400) {
    const std::string deep = R"({"width": )" + std::string(10000, '[') + std::string(10000, ']') + "}";
    const auto res = server_->client().Post("/render", deep, "application/json");
    ASSERT_TRUE(res) << describe(res);
    EXPECT_EQ(res->status, 400);
    EXPECT_EQ(json::parse(res->body).value("field", ""), "width");
    const auto objects = server_->client().Post("/render", std::string(20000, '{'), "application/json");
    ASSERT_TRUE(objects);
    EXPECT_EQ(objects->status, 400);
    expectNormalServed();
}

TEST_F(HostileTest, InvalidUtf8Is400) {
    for (const std::string& body : {std::string("{\"texture\": \"\xff\xfe\"}"), std::string("{\"\xc3\x28\": 1}"),
                                    std::string("{\"shading\": \"\xed\xa0\x80\"}")}) {
        const auto res = server_->client().Post("/render", body, "application/json");
        ASSERT_TRUE(res) << describe(res);
        EXPECT_EQ(res->status, 400) << describe(res);
        EXPECT_TRUE(json::accept(res->body)) << "the error body must itself be valid JSON";
    }
    expectNormalServed();
}

TEST_F(HostileTest, DotDotAndEncodedPathsNeverReachAFile) {
    for (const char* path : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc%2fpasswd", "/app.js/../../etc/passwd",
                             "/%00", "//etc/passwd", "/render/../../etc/passwd"}) {
        const std::string reply =
            testing::exchange(server_->port(), std::string("GET ") + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").bytes;
        EXPECT_TRUE(reply.rfind("HTTP/1.1 4", 0) == 0) << path << ": " << reply.substr(0, 80);
        EXPECT_EQ(reply.find("root:"), std::string::npos) << path;
    }
    expectNormalServed();
}

TEST_F(HostileTest, AConnectionFloodIsCappedNotFatal) {
    // 400 silent connections against 128 threads and 64 waiting places.
    std::vector<int> flood;
    for (int i = 0; i < 400; ++i) {
        const int fd = testing::connectLoopback(server_->port());
        if (fd >= 0) flood.push_back(fd);
    }
    // The flood's connections are dropped once they have sent nothing for the
    // keep-alive timeout (1 s); the normal request waits its turn behind them.
    expectNormalServed(std::chrono::seconds(10));
    EXPECT_TRUE(server_->alive());
    for (int fd : flood) ::close(fd);
    expectNormalServed();
}

TEST(HttpFaults, ALostContextAnswers500AndTheWorkerIsRebuilt) {
    ServerProcess server({"--fault-every", "3"});
    auto client = server.client();
    int failures = 0;
    for (int i = 1; i <= 9; ++i) {
        const auto res = client.Post("/render", kNormal, "application/json");
        ASSERT_TRUE(res) << describe(res);
        if (i % 3 == 0) {
            EXPECT_EQ(res->status, 500) << describe(res);
            EXPECT_EQ(json::parse(res->body).value("error", ""), "internal error while rendering") << res->body;
            ++failures;
        } else {
            ASSERT_EQ(res->status, 200) << "request " << i << ": " << describe(res);
            EXPECT_NO_THROW(decodePng(res->body));
        }
    }
    EXPECT_EQ(failures, 3);
    EXPECT_NE(server.log().find("rebuilding its GL context"), std::string::npos);
    EXPECT_EQ(server.terminate(), 0);
}

TEST(HttpFaults, WhenNoWorkerCanBeRebuiltRequestsFailAtOnce) {
    ServerProcess server({"--workers", "1", "--fault-every", "2", "--fault-rebuild", "fail"});
    auto client = server.client();
    const auto first = client.Post("/render", kNormal, "application/json");
    ASSERT_TRUE(first && first->status == 200) << describe(first);
    const auto lost = client.Post("/render", kNormal, "application/json");
    ASSERT_TRUE(lost);
    EXPECT_EQ(lost->status, 500);
    // The only worker has retired: no request may wait for it.
    const auto start = Clock::now();
    const auto after = client.Post("/render", kNormal, "application/json");
    ASSERT_TRUE(after) << describe(after);
    EXPECT_EQ(after->status, 503);
    EXPECT_NE(after->body.find("no GL worker is left"), std::string::npos) << after->body;
    EXPECT_FALSE(after->get_header_value("Retry-After").empty()) << "every 503 says when to come back";
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(1));
    const auto health = client.Get("/healthz");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 503);
    EXPECT_FALSE(health->get_header_value("Retry-After").empty());
    EXPECT_EQ(json::parse(health->body)["status"], "down");
    EXPECT_EQ(server.terminate(), 0);
}

TEST(HttpFaults, ARenderPastItsDeadlineIs503) {
    ServerProcess server({"--deadline-ms", "1", "--queue", "64"});
    std::vector<std::future<httplib::Result>> burst;
    for (int i = 0; i < 12; ++i)
        burst.push_back(std::async(std::launch::async, [&server, i] {
            return server.client().Post("/render", json{{"width", 512}, {"height", 512}, {"msaa", 4}, {"view", {{"yaw", i}}}}.dump(),
                                        "application/json");
        }));
    int expired = 0;
    for (auto& f : burst) {
        const auto res = f.get();
        ASSERT_TRUE(res) << describe(res);
        if (res->status == 503) {
            EXPECT_NE(res->body.find("past its deadline"), std::string::npos) << res->body;
            EXPECT_EQ(res->get_header_value("Retry-After"), "1");
            ++expired;
        } else {
            ASSERT_EQ(res->status, 200) << describe(res);
            EXPECT_NO_THROW(decodePng(res->body));
        }
    }
    EXPECT_GT(expired, 0);
    EXPECT_EQ(server.terminate(), 0);
}

TEST(HttpAccess, BindsLoopbackByDefault) {
    ifaddrs* list = nullptr;
    ASSERT_EQ(::getifaddrs(&list), 0);
    in_addr outside{};
    bool found = false;
    for (ifaddrs* i = list; i && !found; i = i->ifa_next) {
        if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
        outside = reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr;
        found = (ntohl(outside.s_addr) >> 24) != 127;
    }
    ::freeifaddrs(list);
    if (!found) GTEST_SKIP() << "this machine has no non-loopback IPv4 address";
    ServerProcess server;  // no --host: the default
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(server.port()));
    a.sin_addr = outside;
    const int connected = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    const int error = errno;
    ::close(fd);
    char text[INET_ADDRSTRLEN];
    ::inet_ntop(AF_INET, &outside, text, sizeof text);
    EXPECT_NE(connected, 0) << "the server answered on " << text << ", not only on loopback";
    EXPECT_EQ(error, ECONNREFUSED) << text << ": " << std::strerror(error);
    EXPECT_EQ(server.client().Get("/healthz")->status, 200) << "it does serve loopback";
}

TEST(HttpAccess, ATokenGuardsRenderMetricsAndModels) {
    ServerProcess server({"--auth-token", "s3cret-token"});
    auto client = server.client();
    for (const char* path : {"/render", "/metrics", "/models"}) {
        const auto none = client.Get(path);
        ASSERT_TRUE(none);
        EXPECT_EQ(none->status, 401) << path;
        EXPECT_NE(none->get_header_value("WWW-Authenticate").find("Bearer"), std::string::npos);
        const auto wrong = client.Get(path, {{"Authorization", "Bearer s3cret-tokeN"}});
        ASSERT_TRUE(wrong);
        EXPECT_EQ(wrong->status, 401) << path;
        const auto prefix = client.Get(path, {{"Authorization", "Bearer s3cret"}});
        ASSERT_TRUE(prefix);
        EXPECT_EQ(prefix->status, 401) << path;
    }
    const auto ok = client.Post("/render", {{"Authorization", "Bearer s3cret-token"}}, kNormal, "application/json");
    ASSERT_TRUE(ok && ok->status == 200) << describe(ok);
    const auto models = client.Get("/models", {{"Authorization", "Bearer s3cret-token"}});
    ASSERT_TRUE(models && models->status == 200) << describe(models);
    for (const char* open : {"/", "/healthz", "/app.js"}) {
        const auto res = client.Get(open);
        ASSERT_TRUE(res);
        EXPECT_EQ(res->status, 200) << open;
    }
}

TEST(HttpAccess, TheTokenMayComeFromTheEnvironment) {
    ServerProcess server({}, {"GLSERVE_TOKEN=from-env"});
    auto client = server.client();
    EXPECT_EQ(client.Get("/render")->status, 401);
    EXPECT_EQ(client.Get("/render", {{"Authorization", "Bearer from-env"}})->status, 200);
}

TEST(HttpAccess, CorsIsClosedUnlessAnOriginIsNamed) {
    {
        ServerProcess closed;
        auto client = closed.client();
        const auto res = client.Get("/render?width=16&height=16", {{"Origin", "https://evil.example"}});
        ASSERT_TRUE(res);
        EXPECT_EQ(res->status, 200);
        EXPECT_FALSE(res->has_header("Access-Control-Allow-Origin"));
        const auto preflight = client.Options("/render", {{"Origin", "https://evil.example"}, {"Access-Control-Request-Method", "POST"}});
        ASSERT_TRUE(preflight);
        EXPECT_EQ(preflight->status, 403);
    }
    ServerProcess open({"--cors-origin", "https://app.example"});
    auto client = open.client();
    const auto preflight = client.Options("/render", {{"Origin", "https://app.example"}, {"Access-Control-Request-Method", "POST"}});
    ASSERT_TRUE(preflight);
    EXPECT_EQ(preflight->status, 204);
    EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Origin"), "https://app.example");
    EXPECT_NE(preflight->get_header_value("Access-Control-Allow-Headers").find("Authorization"), std::string::npos);
    const auto res = client.Get("/render?width=16&height=16", {{"Origin", "https://app.example"}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "https://app.example");
    EXPECT_NE(res->get_header_value("Access-Control-Expose-Headers").find("X-View"), std::string::npos);
    const auto other = client.Get("/render?width=16&height=16", {{"Origin", "https://other.example"}});
    ASSERT_TRUE(other);
    EXPECT_FALSE(other->has_header("Access-Control-Allow-Origin"));
}

}  // namespace
}  // namespace glserve
