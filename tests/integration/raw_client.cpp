#include "raw_client.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>

namespace glserve::testing {

int connectLoopback(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

RawReply readUntilClosed(int fd, std::chrono::milliseconds timeout) {
    RawReply reply;
    const auto until = std::chrono::steady_clock::now() + timeout;
    char buffer[16384];
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
        if (left <= 0) break;
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(left)) <= 0) break;
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n <= 0) {
            reply.closed = true;
            break;
        }
        reply.bytes.append(buffer, static_cast<std::size_t>(n));
    }
    return reply;
}

RawReply exchange(int port, const std::string& bytes, std::chrono::milliseconds timeout) {
    const int fd = connectLoopback(port);
    if (fd < 0) return {};
    ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    RawReply reply = readUntilClosed(fd, timeout);
    ::close(fd);
    return reply;
}

int statusOf(const std::string& reply) { return reply.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(reply.c_str() + 9) : 0; }

int answersIn(const std::string& reply) {
    int count = 0;
    // A status line: "HTTP/1.1 " and three digits (an error message may say "HTTP/1.1" too).
    for (std::size_t at = reply.find("HTTP/1.1 "); at != std::string::npos; at = reply.find("HTTP/1.1 ", at + 1))
        if (at + 12 <= reply.size() && std::isdigit(static_cast<unsigned char>(reply[at + 9])) &&
            std::isdigit(static_cast<unsigned char>(reply[at + 10])) && std::isdigit(static_cast<unsigned char>(reply[at + 11])))
            ++count;
    return count;
}

}  // namespace glserve::testing
