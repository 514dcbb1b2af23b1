// The edge on raw sockets: every malformed framing refused and the connection closed, every
// well-formed twin served; bodies bounded whatever their framing; deadlines from a phase's first byte.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "raw_client.h"
#include "server_process.h"

namespace glserve {
namespace {

using testing::answersIn;
using testing::exchange;
using testing::ServerProcess;
using testing::statusOf;
using Clock = std::chrono::steady_clock;

class WireTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { server_ = new ServerProcess({"--read-timeout-ms", "1000"}); }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    static int port() { return server_->port(); }
    static inline ServerProcess* server_ = nullptr;
};

// A request the edge must refuse, with its status, and its well-formed twin, which must be served.
struct WireCase {
    const char* name;
    std::string malformed;
    int status;
    std::string twin;
};

const std::string kRender = "POST /render HTTP/1.1\r\nHost: x\r\n";
const std::string kBody = R"({"width": 8, "height": 8})";  // 25 bytes
const std::string kFollowUp = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";

std::string chunked(const std::string& body) {
    char size[16];
    std::snprintf(size, sizeof size, "%zx", body.size());
    return std::string(size) + "\r\n" + body + "\r\n0\r\n\r\n";
}

std::vector<WireCase> wireCases() {
    const std::string cl = "Content-Length: 25\r\n";
    return {
        {"a bare LF ends a header line", "GET /healthz HTTP/1.1\r\nHost: x\nX-A: b\r\n\r\n", 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\r\n\r\n"},
        {"a bare LF blank line hides headers from a screen (the smuggling shape)",
         "POST /render HTTP/1.1\r\nHost: x\r\nX-A: b\n\nContent-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 400,
         kRender + "X-A: b\r\n" + cl + "\r\n" + kBody},
        {"the request line ends in a bare LF", "GET /healthz HTTP/1.1\nHost: x\r\n\r\n", 400, kFollowUp},
        {"a bare CR inside a value", "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\rc\r\n\r\n", 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: bc\r\n\r\n"},
        {"obs-fold continuation line", "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\r\n c\r\n\r\n", 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b c\r\n\r\n"},
        {"obs-fold with a tab", "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\r\n\tc\r\n\r\n", 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\tc\r\n\r\n"},
        {"whitespace between a name and its colon", kRender + "Content-Length : 25\r\n\r\n" + kBody, 400,
         kRender + "Content-Length: 25\r\n\r\n" + kBody},
        {"a tab between a name and its colon", "GET /healthz HTTP/1.1\r\nHost\t: x\r\n\r\n", 400, kFollowUp},
        {"a name that is not a token", "GET /healthz HTTP/1.1\r\nHost: x\r\nX(A): b\r\n\r\n", 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\r\n\r\n"},
        {"a NUL in a value", std::string("GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: b\0c\r\n\r\n", 44), 400,
         "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: bc\r\n\r\n"},
        {"Transfer-Encoding gzip alone (chunked not last)", kRender + "Transfer-Encoding: gzip\r\n\r\n" + kBody, 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n" + chunked(kBody)},
        {"chunked, then gzip", kRender + "Transfer-Encoding: chunked, gzip\r\n\r\n" + chunked(kBody), 400,
         kRender + "Transfer-Encoding: Chunked\r\n\r\n" + chunked(kBody)},
        {"chunked twice", kRender + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked(kBody), 400,
         kRender + "Transfer-Encoding: CHUNKED\r\n\r\n" + chunked(kBody)},
        {"gzip, then chunked (a coding not decoded here)", kRender + "Transfer-Encoding: gzip, chunked\r\n\r\n" + chunked(kBody), 501,
         kRender + "Transfer-Encoding:  chunked \r\n\r\n" + chunked(kBody)},
        {"Content-Length beside Transfer-Encoding", kRender + cl + "Transfer-Encoding: chunked\r\n\r\n" + chunked(kBody), 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n" + chunked(kBody)},
        {"repeated Content-Length, different", kRender + cl + "Content-Length: 26\r\n\r\n" + kBody + " ", 400,
         kRender + cl + cl + "\r\n" + kBody},
        {"comma-listed Content-Length, different", kRender + "Content-Length: 25, 26\r\n\r\n" + kBody + " ", 400,
         kRender + "Content-Length: 25, 25\r\n\r\n" + kBody},
        {"a Content-Length with a plus sign", kRender + "Content-Length: +25\r\n\r\n" + kBody, 400, kRender + cl + "\r\n" + kBody},
        {"a Content-Length with a minus sign", kRender + "Content-Length: -25\r\n\r\n" + kBody, 400, kRender + cl + "\r\n" + kBody},
        {"a Content-Length with a space inside", kRender + "Content-Length: 2 5\r\n\r\n" + kBody, 400,
         kRender + "Content-Length:  25 \r\n\r\n" + kBody},
        {"a Content-Length in hexadecimal", kRender + "Content-Length: 0x19\r\n\r\n" + kBody, 400, kRender + cl + "\r\n" + kBody},
        {"Transfer-Encoding in HTTP/1.0", "POST /render HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked(kBody), 400,
         "POST /render HTTP/1.0\r\nConnection: keep-alive\r\n" + cl + "\r\n" + kBody},
        {"HTTP/1.1 without Host", "GET /healthz HTTP/1.1\r\n\r\n", 400, kFollowUp},
        {"two Host headers", "GET /healthz HTTP/1.1\r\nHost: x\r\nHost: y\r\n\r\n", 400, kFollowUp},
        {"two spaces in the request line", "GET  /healthz HTTP/1.1\r\nHost: x\r\n\r\n", 400, kFollowUp},
        {"a target that is not a path", "GET healthz HTTP/1.1\r\nHost: x\r\n\r\n", 400, kFollowUp},
        {"HTTP/2.0 in the request line", "GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n", 505, kFollowUp},
        {"a method not implemented", "BREW /healthz HTTP/1.1\r\nHost: x\r\n\r\n", 501, kFollowUp},
        {"a chunk size line ending in a bare LF", kRender + "Transfer-Encoding: chunked\r\n\r\n19\n" + kBody + "\r\n0\r\n\r\n", 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n19\r\n" + kBody + "\r\n0\r\n\r\n"},
        {"a chunk longer than its size", kRender + "Transfer-Encoding: chunked\r\n\r\n18\r\n" + kBody + "\r\n0\r\n\r\n", 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n19;name=value\r\n" + kBody + "\r\n0\r\n\r\n"},
        {"a chunk size that is not hexadecimal", kRender + "Transfer-Encoding: chunked\r\n\r\n-19\r\n" + kBody + "\r\n0\r\n\r\n", 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n0019\r\n" + kBody + "\r\n0\r\n\r\n"},
        {"a trailer line folded", kRender + "Transfer-Encoding: chunked\r\n\r\n19\r\n" + kBody + "\r\n0\r\nX-T: a\r\n b\r\n\r\n", 400,
         kRender + "Transfer-Encoding: chunked\r\n\r\n19\r\n" + kBody + "\r\n0\r\nX-T: a b\r\n\r\n"},
    };
}

TEST_F(WireTest, EveryMalformedFramingIsRefusedAndClosedAndItsTwinServed) {
    for (const WireCase& c : wireCases()) {
        SCOPED_TRACE(c.name);
        // A well-formed request follows each: nothing after a refusal may be read as a request.
        const auto refused = exchange(port(), c.malformed + kFollowUp);
        EXPECT_EQ(statusOf(refused.bytes), c.status) << refused.bytes.substr(0, 300);
        EXPECT_EQ(answersIn(refused.bytes), 1) << "something after the refused request was served:\n" << refused.bytes.substr(0, 600);
        EXPECT_TRUE(refused.closed) << "the connection stayed open after a refusal";
        EXPECT_NE(refused.bytes.find("Connection: close"), std::string::npos);
        EXPECT_NE(refused.bytes.find("{\"error\":"), std::string::npos) << refused.bytes.substr(0, 300);

        const auto served = exchange(port(), c.twin + "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
        EXPECT_EQ(statusOf(served.bytes), 200) << "the well-formed twin was not served:\n" << served.bytes.substr(0, 300);
        EXPECT_EQ(answersIn(served.bytes), 2) << served.bytes.substr(0, 600);
    }
}

TEST_F(WireTest, AChunkedBodyOverTheLimitIs413BeforeTheRestIsSent) {
    const int fd = testing::connectLoopback(port());
    ASSERT_GE(fd, 0);
    const std::string head = kRender + "Transfer-Encoding: chunked\r\n\r\n";
    ASSERT_EQ(::send(fd, head.data(), head.size(), MSG_NOSIGNAL), ssize_t(head.size()));
    const std::string chunk = "4000\r\n" + std::string(16384, ' ') + "\r\n";  // 16 KiB of JSON whitespace
    std::size_t sent = 0;
    bool answered = false;
    // 3 MiB offered in 16 KiB chunks; the answer must come once 64 KiB have passed.
    while (sent < 3u * 1024 * 1024 && !answered) {
        if (::send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL) < 0) break;
        sent += 16384;
        pollfd p{fd, POLLIN, 0};
        answered = ::poll(&p, 1, 20) > 0;
    }
    const auto reply = testing::readUntilClosed(fd, std::chrono::milliseconds(3000));
    ::close(fd);
    EXPECT_EQ(statusOf(reply.bytes), 413) << reply.bytes.substr(0, 300);
    EXPECT_NE(reply.bytes.find("64 KiB"), std::string::npos) << reply.bytes.substr(0, 300);
    EXPECT_LE(sent, 256u * 1024) << "the server read on past the limit before answering";
    EXPECT_TRUE(reply.closed);
}

TEST_F(WireTest, ChunkedAndContentLengthBodiesGetTheSameFrame) {
    const auto byLength = exchange(port(), kRender + "Connection: close\r\nContent-Length: 25\r\n\r\n" + kBody);
    const auto byChunks = exchange(port(), kRender + "Connection: close\r\nTransfer-Encoding: chunked\r\n\r\n"
                                           "5\r\n{\"wid\r\n14\r\nth\": 8, \"height\": 8}\r\n0\r\nX-Trailer: ignored\r\n\r\n");
    ASSERT_EQ(statusOf(byLength.bytes), 200) << byLength.bytes.substr(0, 300);
    ASSERT_EQ(statusOf(byChunks.bytes), 200) << byChunks.bytes.substr(0, 300);
    const auto bodyOf = [](const std::string& reply) { return reply.substr(reply.find("\r\n\r\n") + 4); };
    EXPECT_EQ(bodyOf(byLength.bytes), bodyOf(byChunks.bytes));
}

TEST_F(WireTest, ChunkFramingOfTinyChunksOrLongExtensionsIsBounded) {
    // 64 KiB of body in one-byte chunks is 320 KiB on the wire: refused past the framing budget.
    std::string tiny = kRender + "Transfer-Encoding: chunked\r\n\r\n";
    for (int i = 0; i < 8000; ++i) tiny += "1\r\n \r\n";
    EXPECT_EQ(statusOf(exchange(port(), tiny).bytes), 413);
    const auto longExtension = exchange(port(), kRender + "Transfer-Encoding: chunked\r\n\r\n19;" + std::string(2000, 'e') + "\r\n" + kBody + "\r\n0\r\n\r\n");
    EXPECT_EQ(statusOf(longExtension.bytes), 400) << longExtension.bytes.substr(0, 300);
    const auto hugeSize = exchange(port(), kRender + "Transfer-Encoding: chunked\r\n\r\nffffffffffffffffffff\r\n");
    EXPECT_EQ(statusOf(hugeSize.bytes), 413) << hugeSize.bytes.substr(0, 300);
}

TEST_F(WireTest, ExpectContinueIsAnsweredBeforeTheBody) {
    const int fd = testing::connectLoopback(port());
    const std::string head = kRender + "Expect: 100-continue\r\nConnection: close\r\nContent-Length: 25\r\n\r\n";
    ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
    char interim[64] = {};
    pollfd p{fd, POLLIN, 0};
    ASSERT_GT(::poll(&p, 1, 1000), 0) << "no 100 Continue";
    const ssize_t n = ::recv(fd, interim, sizeof interim - 1, 0);
    EXPECT_EQ(std::string(interim, std::size_t(std::max<ssize_t>(n, 0))), "HTTP/1.1 100 Continue\r\n\r\n");
    ::send(fd, kBody.data(), kBody.size(), MSG_NOSIGNAL);
    const auto reply = testing::readUntilClosed(fd, std::chrono::milliseconds(3000));
    ::close(fd);
    EXPECT_EQ(statusOf(reply.bytes), 200) << reply.bytes.substr(0, 200);
    EXPECT_EQ(answersIn(reply.bytes), 1) << "a second 100 Continue or answer:\n" << reply.bytes.substr(0, 300);
}

TEST_F(WireTest, AHugeContentLengthIs413AtOnce) {
    const auto start = Clock::now();
    const auto reply = exchange(port(), kRender + "Content-Length: 99999999999999999999\r\n\r\n{}");
    EXPECT_EQ(statusOf(reply.bytes), 413) << reply.bytes.substr(0, 300);
    EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(500)) << "answered at once, not after waiting for the body";
}

TEST_F(WireTest, PipelinedRequestsAreAnsweredInOrder) {
    const std::string reply = exchange(port(), kFollowUp + "GET /no-such-page HTTP/1.1\r\nHost: x\r\n\r\n" + kRender +
                                                   "Content-Length: 27\r\n\r\n{\"width\": 8, \"height\": 8}  "
                                                   "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
                                  .bytes;
    const auto first = reply.find("HTTP/1.1 200");
    const auto second = reply.find("HTTP/1.1 404", first);
    const auto third = reply.find("HTTP/1.1 200", second);
    const auto fourth = reply.find("HTTP/1.1 200", third + 1);
    ASSERT_NE(first, std::string::npos) << reply.substr(0, 400);
    ASSERT_NE(second, std::string::npos) << "the second pipelined request was dropped:\n" << reply.substr(0, 400);
    ASSERT_NE(third, std::string::npos) << reply.substr(0, 400);
    EXPECT_NE(reply.find("image/png", second), std::string::npos);
    EXPECT_NE(fourth, std::string::npos) << reply.substr(0, 400);
}

// Sends `bytes` one at a time, `gap` apart (each byte well inside a per-read timeout);
// returns how long after the first byte the server closed, or `giveUp`.
std::chrono::milliseconds trickle(int port, const std::string& bytes, std::chrono::milliseconds gap, std::chrono::milliseconds giveUp,
                                  std::string* answer) {
    const int fd = testing::connectLoopback(port);
    const auto start = Clock::now();
    std::size_t at = 0;
    while (Clock::now() - start < giveUp) {
        if (at < bytes.size() && ::send(fd, &bytes[at++], 1, MSG_NOSIGNAL) < 0) break;
        const auto reply = testing::readUntilClosed(fd, gap);
        *answer += reply.bytes;
        if (reply.closed) break;
    }
    ::close(fd);
    return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
}

TEST_F(WireTest, AHeadTrickledInHasADeadlineFromItsFirstByte) {
    // A byte every 200 ms: never silent for the 1000 ms timeout, but the head is not whole after it.
    std::string answer;
    const auto closedAfter = trickle(port(), "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(200, 'a') + "\r\n\r\n",
                                     std::chrono::milliseconds(200), std::chrono::milliseconds(8000), &answer);
    EXPECT_LT(closedAfter, std::chrono::milliseconds(2500)) << "a trickled head kept its connection";
    EXPECT_EQ(statusOf(answer), 408) << answer.substr(0, 200);
    const auto metrics = server_->client().Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_NE(metrics->body.find("glserve_connections_closed_total{reason=\"head_timeout\"}"), std::string::npos);
}

TEST_F(WireTest, ABodyTrickledInHasADeadlineScaledByItsLength) {
    std::string answer;
    const std::string body(200, ' ');
    // The head at once, then the body a byte every 200 ms: 1000 ms plus 200 bytes at 64 KiB/s is its deadline.
    const int fd = testing::connectLoopback(port());
    const std::string head = kRender + "Content-Length: 200\r\n\r\n";
    ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
    const auto start = Clock::now();
    bool closed = false;
    for (std::size_t i = 0; i < body.size() && !closed && Clock::now() - start < std::chrono::seconds(8); ++i) {
        ::send(fd, &body[i], 1, MSG_NOSIGNAL);
        const auto reply = testing::readUntilClosed(fd, std::chrono::milliseconds(200));
        answer += reply.bytes;
        closed = reply.closed;
    }
    ::close(fd);
    EXPECT_TRUE(closed);
    EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(2500)) << "a trickled body kept its connection";
    EXPECT_EQ(statusOf(answer), 408) << answer.substr(0, 200);
    const auto metrics = server_->client().Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_NE(metrics->body.find("glserve_connections_closed_total{reason=\"body_timeout\"}"), std::string::npos);
}

}  // namespace
}  // namespace glserve
