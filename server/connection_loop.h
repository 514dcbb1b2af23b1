// The edge: one thread reads every connection's requests (epoll), whole requests go to handler threads, answers go back out.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <variant>

#include "request_body.h"
#include "request_head.h"

namespace glserve {

// A body that streams to a file rather than memory (an upload), with its own limit.
struct StreamedBody {
    std::shared_ptr<BodyFile> file;
    std::size_t maxBytes = 0;
};

// Chooses, from a whole head, where its body goes: memory under maxBody
// (monostate), a file (StreamedBody), or nowhere: refused at once, before
// a byte of it is read (an upload without its token, or with uploads off).
using BodyRoute = std::function<std::variant<std::monostate, StreamedBody, WireRefusal>(const RequestHead&)>;

// The limits of the edge. Every phase of a connection has a deadline from
// its first byte, so a client's pace cannot hold anything for longer: a head
// must be whole within headTimeout; a body and an answer get their base
// timeout plus the time their bytes so far take at minBytesPerSecond, so
// they must keep moving at that pace (a body's whole deadline is then at
// most its base plus its declared length at that pace).
struct EdgeLimits {
    std::size_t maxConnections = 1024;              // past it, new connections wait in the kernel's backlog
    std::chrono::milliseconds idleTimeout{5000};    // a new or keep-alive connection's wait for a request's first byte
    std::chrono::milliseconds headTimeout{5000};    // first byte of a head to its blank line
    std::chrono::milliseconds bodyTimeout{5000};
    std::chrono::milliseconds writeTimeout{5000};
    std::size_t minBytesPerSecond = 64 * 1024;
    std::size_t maxBody = 64 * 1024;                // decoded bytes, whatever the framing; past it 413
    std::size_t maxRequestsPerConnection = 1000;
    int handlerThreads = 16;
    BodyRoute bodyRoute;  // empty: every body in memory
};

// A request as the edge read it: one head, one decoded body.
struct EdgeRequest {
    RequestHead head;
    std::string body;                    // empty where it streamed to bodyFile
    std::shared_ptr<BodyFile> bodyFile;  // the whole body, when its route streamed it (BodyRoute)
    bool closeAfter = false;  // the connection closes after this answer (the client asked, its last request, or stopping)
    std::string peerIp, localIp;
    int peerPort = 0, localPort = 0;
};

// What a handler answers: the bytes to write, and whether to close after them.
struct EdgeAnswer {
    std::string bytes;
    bool close = false;
};

using EdgeHandler = std::function<EdgeAnswer(EdgeRequest&)>;

// Why the edge closed a connection on its own.
enum class EdgeClose { IdleTimeout, HeadTimeout, BodyTimeout, WriteTimeout, Refused, ClientGone };
const char* edgeCloseName(EdgeClose reason);

// What the edge tells the service about (metrics, the log); called on the loop's thread.
struct EdgeEvents {
    std::function<void(const WireRefusal&)> refused;
    std::function<void(EdgeClose)> closed;
};

class ConnectionLoop {
public:
    ConnectionLoop(EdgeLimits limits, EdgeHandler handler, EdgeEvents events);
    ~ConnectionLoop();
    ConnectionLoop(const ConnectionLoop&) = delete;
    ConnectionLoop& operator=(const ConnectionLoop&) = delete;

    // Binds and listens on host:port (port 0: any free one); returns the port; throws if it cannot.
    int bind(const std::string& host, int port);
    // Serves until stop(); then finishes the requests it has begun (their
    // answers written) and returns.
    void run();
    // Stops accepting; safe from any thread.
    void stop();
    bool running() const { return running_.load(); }
    const EdgeLimits& limits() const { return limits_; }

private:
    struct Impl;
    EdgeLimits limits_;
    std::unique_ptr<Impl> impl_;
    std::atomic<bool> running_{false};
};

}  // namespace glserve
