// The service across its routes, against the real server: what the ETag is made of, the stages
// Server-Timing and /metrics report, the encode gate, what a 500 says, a SIGTERM during start-up.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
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

std::string describe(const httplib::Result& res) {
    if (!res) return "no response: " + httplib::to_string(res.error());
    return std::to_string(res->status) + " " + res->body.substr(0, 300);
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = std::string(GLSERVE_TEST_OUTPUT_DIR) + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string etagOf(ServerProcess& server) {
    const auto res = server.client().Get("/render?width=32&height=32&msaa=0");
    EXPECT_TRUE(res && res->status == 200) << describe(res);
    return res ? res->get_header_value("ETag") : "";
}

TEST(HttpETag, TheMeshIsPartOfTheETag) {
    const std::string house = writeFile("house-copy.json", readFile(GLSERVE_SOURCE_DIR "/assets/house.json"));
    const std::string triangle = writeFile("triangle.json", R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],
        "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,1], "indices":[0,1,2]})");
    ServerProcess builtin;
    ServerProcess sameMesh({"--mesh", house});
    ServerProcess otherMesh({"--mesh", triangle});
    const std::string a = etagOf(builtin), b = etagOf(sameMesh), c = etagOf(otherMesh);
    EXPECT_EQ(a, b) << "the built-in house and a copy of its file are the same content";
    EXPECT_NE(a, c) << "a different mesh renders different bytes, so its ETag must differ";
}

TEST(HttpTiming, ResolveIsItsOwnStage) {
    ServerProcess server;
    auto client = server.client();
    const auto res = client.Post("/render", R"({"width": 128, "height": 128, "msaa": 4})", "application/json");
    ASSERT_TRUE(res && res->status == 200) << describe(res);
    const std::string timing = res->get_header_value("Server-Timing");
    EXPECT_NE(timing.find("resolve;dur="), std::string::npos) << timing;
    std::string body;
    for (int i = 0; i < 100 && body.find("stage=\"resolve\"") == std::string::npos; ++i) {
        if (i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto metrics = client.Get("/metrics");
        ASSERT_TRUE(metrics);
        body = metrics->body;
    }
    EXPECT_NE(body.find("glserve_stage_seconds_count{stage=\"resolve\"} 1"), std::string::npos) << body;
}

TEST(HttpEncodeGate, ABurstOfExpensiveEncodesDoesNotStarveANormalRequest) {
    ServerProcess server({"--deadline-ms", "3000"});
    const std::string expensive = R"({"width": 2048, "height": 2048, "msaa": 0, "png": {"level": 9, "filter": "all"}})";
    std::vector<std::future<httplib::Result>> burst;
    for (int i = 0; i < 24; ++i)
        burst.push_back(std::async(std::launch::async, [&] {
            auto client = server.client();
            client.set_read_timeout(120, 0);
            return client.Post("/render", expensive, "application/json");
        }));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the burst is in flight
    for (int i = 0; i < 3; ++i) {
        const auto start = Clock::now();
        const auto res = server.client().Post("/render", json{{"width", 256}, {"height", 256}, {"view", {{"yaw", i}}}}.dump(),
                                              "application/json");
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        ASSERT_TRUE(res && res->status == 200) << describe(res);
        EXPECT_LT(seconds, 0.5) << "normal request " << i << " waited " << seconds
                                << " s behind the expensive encodes; Server-Timing: " << res->get_header_value("Server-Timing");
    }
    int encoded = 0;
    for (auto& f : burst) {
        const auto res = f.get();
        ASSERT_TRUE(res) << describe(res);
        if (res->status == 200) {
            ++encoded;
            continue;
        }
        ASSERT_EQ(res->status, 503) << describe(res);
        EXPECT_EQ(res->get_header_value("Retry-After"), "1");
        EXPECT_NE(json::parse(res->body).value("error", "").find("retry"), std::string::npos) << res->body;
    }
    EXPECT_GT(encoded, 0);
    EXPECT_EQ(server.terminate(), 0) << server.log();
}

TEST(HttpErrors, A500NamesARequestIdNotTheInternalText) {
    ServerProcess server({"--fault-every", "2"});
    auto client = server.client();
    const std::string request = R"({"width": 32, "height": 32})";
    const auto ok = client.Post("/render", request, "application/json");
    ASSERT_TRUE(ok && ok->status == 200) << describe(ok);
    EXPECT_FALSE(ok->get_header_value("X-Request-Id").empty());
    const auto failed = client.Post("/render", request, "application/json");
    ASSERT_TRUE(failed) << describe(failed);
    EXPECT_EQ(failed->status, 500);
    EXPECT_EQ(failed->body.find("injected"), std::string::npos) << failed->body;
    EXPECT_EQ(failed->body.find("GL context"), std::string::npos) << failed->body;
    const json body = json::parse(failed->body);
    EXPECT_EQ(body.value("error", ""), "internal error while rendering");
    const std::string id = body.value("request_id", "");
    ASSERT_FALSE(id.empty()) << failed->body;
    EXPECT_EQ(failed->get_header_value("X-Request-Id"), id);
    EXPECT_NE(ok->get_header_value("X-Request-Id"), id);
    const std::string log = server.log();
    const auto line = log.find(id);
    ASSERT_NE(line, std::string::npos) << log;
    EXPECT_NE(log.find("injected fault", line), std::string::npos) << "the log keeps the reason, with the id:\n" << log;
    EXPECT_EQ(server.terminate(), 0);
}

// Spawns a server, sends SIGTERM once it has written its first log line (its
// handlers are installed by then, its GL contexts not yet made), and expects exit 0 within 5 s.
void expectAnEarlySigtermExitsCleanly(const std::string& logPath) {
    ::unlink(logPath.c_str());  // an earlier run's lines must not pass for this one's
    const int pid = testing::spawnGlserve({"serve", "--port", "0"}, {}, logPath);
    const auto started = Clock::now();
    while (readFile(logPath).empty() && Clock::now() - started < std::chrono::seconds(10))
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ::kill(pid, SIGTERM);
    const auto signalled = Clock::now();
    int status = 0;
    bool exited = false;
    while (!exited && Clock::now() - signalled < std::chrono::seconds(5)) {
        exited = ::waitpid(pid, &status, WNOHANG) == pid;
        if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!exited) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
    }
    const std::string log = readFile(logPath);
    ASSERT_TRUE(exited) << "still running 5 s after an early SIGTERM:\n" << log;
    ASSERT_TRUE(WIFEXITED(status)) << log;
    EXPECT_EQ(WEXITSTATUS(status), 0) << log;
}

TEST(HttpShutdown, ASigtermDuringStartUpExitsCleanly) {
    // Three times: the signal lands at a different moment of start-up each time.
    for (int i = 0; i < 3; ++i)
        expectAnEarlySigtermExitsCleanly(std::string(GLSERVE_TEST_OUTPUT_DIR) + "/early-sigterm-" + std::to_string(i) + ".log");
}

TEST(HttpShutdown, RequestsSentJustBeforeASigtermAreAnsweredNotReset) {
    ServerProcess server;
    // Connections idle after an answer: closed at the stop, by a clean half-close.
    std::vector<int> idle;
    for (int i = 0; i < 4; ++i) {
        const int fd = testing::connectLoopback(server.port());
        const std::string request = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
        ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
        char buffer[4096];
        ASSERT_GT(::recv(fd, buffer, sizeof buffer, 0), 0);
        idle.push_back(fd);
    }
    // Requests on the wire as the signal comes: some read, some still in the kernel or the backlog.
    std::vector<int> sent;
    for (int i = 0; i < 24; ++i) {
        const int fd = testing::connectLoopback(server.port());
        ASSERT_GE(fd, 0);
        const std::string request = "GET /render?width=16&height=16&view.yaw=" + std::to_string(i) + " HTTP/1.1\r\nHost: x\r\n\r\n";
        ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
        sent.push_back(fd);
    }
    auto stopping = std::async(std::launch::async, [&] { return server.terminate(); });
    for (std::size_t i = 0; i < sent.size(); ++i) {
        const auto reply = testing::readUntilClosed(sent[i], std::chrono::milliseconds(5000));
        ::close(sent[i]);
        EXPECT_EQ(testing::statusOf(reply.bytes), 200) << "request " << i << " sent before the stop was lost: " << reply.bytes.substr(0, 120);
        EXPECT_TRUE(reply.closed) << "request " << i << ": the connection was left open after the stop";
    }
    for (int fd : idle) {
        const auto reply = testing::readUntilClosed(fd, std::chrono::milliseconds(5000));
        ::close(fd);
        EXPECT_TRUE(reply.closed) << "an idle connection was left open after the stop";
        EXPECT_TRUE(reply.bytes.empty()) << reply.bytes.substr(0, 120);
    }
    EXPECT_EQ(stopping.get(), 0) << server.log();
}

}  // namespace
}  // namespace glserve
