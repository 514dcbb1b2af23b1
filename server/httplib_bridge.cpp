#include "httplib_bridge.h"

#include <algorithm>
#include <cstring>

namespace glserve {
namespace {

bool isFramingField(const std::string& name) {
    for (const char* dropped : {"Content-Length", "Transfer-Encoding", "Expect", "Connection", "Keep-Alive", "TE", "Trailer"})
        if (strcasecmp(name.c_str(), dropped) == 0) return true;
    return false;
}

// A stream over one canonical request: reads come from it, writes are collected into the answer.
class ReplayStream final : public httplib::Stream {
public:
    ReplayStream(const std::string& input, const EdgeRequest& request) : input_(input), request_(request) {}

    bool is_readable() const override { return at_ < input_.size(); }
    bool is_writable() const override { return true; }
    ssize_t read(char* ptr, size_t size) override {
        const std::size_t n = std::min(size, input_.size() - at_);
        std::memcpy(ptr, input_.data() + at_, n);
        at_ += n;
        return static_cast<ssize_t>(n);
    }
    ssize_t write(const char* ptr, size_t size) override {
        output_.append(ptr, size);
        return static_cast<ssize_t>(size);
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        ip = request_.peerIp;
        port = request_.peerPort;
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override {
        ip = request_.localIp;
        port = request_.localPort;
    }
    socket_t socket() const override { return INVALID_SOCKET; }

    std::string takeOutput() { return std::move(output_); }

private:
    const std::string& input_;
    const EdgeRequest& request_;
    std::size_t at_ = 0;
    std::string output_;
};

}  // namespace

std::string canonicalRequest(const EdgeRequest& request) {
    const RequestHead& head = request.head;
    std::string out;
    out.reserve(head.bytes + request.body.size() + 32);
    out += head.method + " " + head.target + " " + head.version + "\r\n";
    // A body that streamed to a file reaches its route by that file, not here;
    // its Content-Type stays out too, or cpp-httplib would parse a multipart
    // body it never gets (the route reads the type from the head).
    for (const auto& [name, value] : head.fields)
        if (!isFramingField(name) && !(request.bodyFile && strcasecmp(name.c_str(), "Content-Type") == 0))
            out += name + ": " + value + "\r\n";
    // Always a length, even 0: without one, cpp-httplib would read a POST's body to the end of the stream.
    out += "Content-Length: " + std::to_string(request.body.size()) + "\r\n\r\n";
    out += request.body;
    return out;
}

EdgeAnswer RouterServer::answer(const EdgeRequest& request) {
    const std::string input = canonicalRequest(request);
    ReplayStream stream(input, request);
    // cpp-httplib's own verdict on keep-alive (`closed`) is not asked: it
    // would read HTTP/1.0 without the Connection field the edge removed. The
    // edge decided (closeAfter), and cpp-httplib wrote its answer by that.
    bool closed = false;
    const bool answered = process_request(stream, request.closeAfter, closed, nullptr);
    return {stream.takeOutput(), request.closeAfter || !answered};
}

}  // namespace glserve
