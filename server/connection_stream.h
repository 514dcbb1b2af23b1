// One connection's byte stream for cpp-httplib, keeping its read-ahead between requests so pipelined ones survive.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include <httplib.h>

namespace glserve {

// cpp-httplib makes a new stream, with a new read-ahead buffer, for each
// request of a connection, and waits on the socket before the next: the bytes
// of a second pipelined request, already read ahead, are lost and the
// connection idles out (its issue #1271). This stream lives as long as the
// connection, so the next request starts where the last one ended.
class ConnectionStream final : public httplib::Stream {
public:
    ConnectionStream(int socket, std::chrono::milliseconds readTimeout, std::chrono::milliseconds writeTimeout);

    bool is_readable() const override;
    bool is_writable() const override;
    ssize_t read(char* ptr, size_t size) override;
    ssize_t write(const char* ptr, size_t size) override;
    void get_remote_ip_and_port(std::string& ip, int& port) const override;
    void get_local_ip_and_port(std::string& ip, int& port) const override;
    int socket() const override { return socket_; }

    // Waits up to `idle` for a request's first byte; false when the client
    // closed, stayed silent, or `stopping` turned true meanwhile.
    bool awaitRequest(std::chrono::milliseconds idle, const std::function<bool()>& stopping);

    enum class Head { Complete, TooLarge, Cut };
    // Reads ahead, without consuming, until the request line and headers are
    // buffered (`head` then views them, blank line included); TooLarge past
    // `limit` bytes; Cut when the client closed or went silent first.
    Head bufferHead(std::size_t limit, std::string_view& head);

private:
    // One recv after waiting up to the read timeout; false on silence, close or error.
    bool fill();
    std::size_t buffered() const { return buffer_.size() - start_; }

    int socket_;
    int readTimeoutMs_, writeTimeoutMs_;
    std::string buffer_;     // read ahead; what is before start_ is consumed
    std::size_t start_ = 0;
};

// Half-closes, then reads and drops what the client still sends for a moment,
// so that closing with unread bytes does not reset the answer just written.
void lingeringClose(int socket);

}  // namespace glserve
