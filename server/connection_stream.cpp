#include "connection_stream.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace glserve {
namespace {

int toMs(std::chrono::milliseconds d) { return static_cast<int>(std::max<long long>(0, d.count())); }

bool waitFor(int socket, short events, int timeoutMs) {
    pollfd p{socket, events, 0};
    int n;
    do {
        n = ::poll(&p, 1, timeoutMs);
    } while (n < 0 && errno == EINTR);
    return n > 0;
}

void describeAddress(const sockaddr_storage& address, socklen_t length, std::string& ip, int& port) {
    char host[NI_MAXHOST], service[NI_MAXSERV];
    if (::getnameinfo(reinterpret_cast<const sockaddr*>(&address), length, host, sizeof host, service, sizeof service,
                      NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
        ip = host;
        port = std::atoi(service);
    }
}

}  // namespace

ConnectionStream::ConnectionStream(int socket, std::chrono::milliseconds readTimeout, std::chrono::milliseconds writeTimeout)
    : socket_(socket), readTimeoutMs_(toMs(readTimeout)), writeTimeoutMs_(toMs(writeTimeout)) {}

bool ConnectionStream::is_readable() const { return buffered() > 0 || waitFor(socket_, POLLIN, readTimeoutMs_); }

bool ConnectionStream::is_writable() const { return waitFor(socket_, POLLOUT, writeTimeoutMs_); }

bool ConnectionStream::fill() {
    if (!waitFor(socket_, POLLIN, readTimeoutMs_)) return false;
    if (start_ > 0 && start_ == buffer_.size()) {
        buffer_.clear();
        start_ = 0;
    } else if (start_ > 64 * 1024) {  // keep the buffer from creeping forward for ever
        buffer_.erase(0, start_);
        start_ = 0;
    }
    char chunk[16 * 1024];
    ssize_t n;
    do {
        n = ::recv(socket_, chunk, sizeof chunk, 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
    if (buffered() == 0 && !fill()) return -1;
    const std::size_t n = std::min(size, buffered());
    std::memcpy(ptr, buffer_.data() + start_, n);
    start_ += n;
    return static_cast<ssize_t>(n);
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
    if (!is_writable()) return -1;
    ssize_t n;
    do {
        n = ::send(socket_, ptr, size, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    return n;
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getpeername(socket_, reinterpret_cast<sockaddr*>(&address), &length) == 0) describeAddress(address, length, ip, port);
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
    sockaddr_storage address{};
    socklen_t length = sizeof address;
    if (::getsockname(socket_, reinterpret_cast<sockaddr*>(&address), &length) == 0) describeAddress(address, length, ip, port);
}

bool ConnectionStream::awaitRequest(std::chrono::milliseconds idle, const std::function<bool()>& stopping) {
    if (buffered() > 0) return true;
    // In slices, so that a stopping server does not wait out every idle keep-alive connection.
    const auto until = std::chrono::steady_clock::now() + idle;
    while (!stopping()) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
        if (left.count() <= 0) return false;
        if (waitFor(socket_, POLLIN, std::min(toMs(left), 50))) return true;
    }
    return false;
}

ConnectionStream::Head ConnectionStream::bufferHead(std::size_t limit, std::string_view& head) {
    std::size_t searched = 0;
    while (true) {
        const std::string_view pending(buffer_.data() + start_, buffered());
        // Back up three bytes: the blank line may straddle two reads.
        const std::size_t from = searched > 3 ? searched - 3 : 0;
        const std::size_t crlf = pending.find("\r\n\r\n", from), lf = pending.find("\n\n", from);
        const std::size_t end = std::min(crlf == std::string_view::npos ? crlf : crlf + 4, lf == std::string_view::npos ? lf : lf + 2);
        if (end != std::string_view::npos && end <= limit) {
            head = pending.substr(0, end);
            return Head::Complete;
        }
        if (pending.size() > limit) return Head::TooLarge;
        searched = pending.size();
        if (!fill()) return Head::Cut;
    }
}

void lingeringClose(int socket) {
    ::shutdown(socket, SHUT_WR);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    char sink[16 * 1024];
    std::size_t drained = 0;
    while (drained < 1024 * 1024 && std::chrono::steady_clock::now() < until && waitFor(socket, POLLIN, 100)) {
        const ssize_t n = ::recv(socket, sink, sizeof sink, 0);
        if (n <= 0) break;
        drained += static_cast<std::size_t>(n);
    }
    ::close(socket);
}

}  // namespace glserve
