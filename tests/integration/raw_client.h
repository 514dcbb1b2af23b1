// A client on a raw loopback socket, for what an HTTP library would not send: malformed heads, slow bytes.
#pragma once

#include <chrono>
#include <string>

namespace glserve::testing {

// A connected TCP socket to 127.0.0.1:port, or -1.
int connectLoopback(int port);

struct RawReply {
    std::string bytes;    // everything the server sent
    bool closed = false;  // the server closed the connection (not: the wait ran out)
};

// Sends `bytes`, then reads until the server closes or `timeout` passes.
RawReply exchange(int port, const std::string& bytes, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000));
// Reads from `fd` until the server closes or `timeout` passes.
RawReply readUntilClosed(int fd, std::chrono::milliseconds timeout);

// The status of the first answer in `reply` (0: none), and how many answers it holds.
int statusOf(const std::string& reply);
int answersIn(const std::string& reply);

}  // namespace glserve::testing
