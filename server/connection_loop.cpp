#include "connection_loop.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "log.h"
#include "request_body.h"

namespace glserve {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kReadChunk = 16 * 1024;
constexpr std::uint64_t kListenId = 0, kWakeId = 1;  // epoll ids that are not connections

void describeAddress(const sockaddr_storage& address, socklen_t length, std::string& ip, int& port) {
    char host[NI_MAXHOST], service[NI_MAXSERV];
    if (::getnameinfo(reinterpret_cast<const sockaddr*>(&address), length, host, sizeof host, service, sizeof service,
                      NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
        ip = host;
        port = std::atoi(service);
    }
}

// An answer the edge writes itself (a refusal, a timeout): JSON like every other error, then close.
std::string edgeAnswer(int status, const std::string& error, const std::string& headers = {}) {
    const std::string body = nlohmann::json{{"error", error}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return "HTTP/1.1 " + std::to_string(status) + " " + reasonPhrase(status) +
           "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
           "\r\n" + headers + "Connection: close\r\n\r\n" + body;
}

std::chrono::milliseconds atRate(std::uint64_t bytes, std::size_t bytesPerSecond) {
    return std::chrono::milliseconds(bytes * 1000 / std::max<std::size_t>(bytesPerSecond, 1));
}

// Raises the soft open-file limit to the hard one; returns how many descriptors may be open.
std::size_t raiseOpenFileLimit() {
    rlimit limit{};
    if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return 1024;
    if (limit.rlim_cur < limit.rlim_max) {
        limit.rlim_cur = limit.rlim_max;
        ::setrlimit(RLIMIT_NOFILE, &limit);
        ::getrlimit(RLIMIT_NOFILE, &limit);
    }
    return static_cast<std::size_t>(std::min<rlim_t>(limit.rlim_cur, 1u << 20));
}

// Handler threads: whole requests in, answers out; the loop is woken for each answer.
class HandlerThreads {
public:
    struct Done {
        std::uint64_t connection;
        EdgeAnswer answer;
    };

    HandlerThreads(int threads, EdgeHandler handler, int wakeFd) : handler_(std::move(handler)), wakeFd_(wakeFd) {
        for (int i = 0; i < threads; ++i) threads_.emplace_back(&HandlerThreads::work, this);
    }
    ~HandlerThreads() {
        {
            const std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        hasWork_.notify_all();
        for (auto& t : threads_) t.join();
    }
    // Never blocks: the jobs are at most one per connection, and connections are bounded.
    void submit(std::uint64_t connection, EdgeRequest request) {
        {
            const std::lock_guard lock(mutex_);
            jobs_.push_back({connection, std::move(request)});
        }
        hasWork_.notify_one();
    }
    std::vector<Done> takeDone() {
        const std::lock_guard lock(mutex_);
        return std::exchange(done_, {});
    }

private:
    struct Job {
        std::uint64_t connection;
        EdgeRequest request;
    };
    void work() {
        while (true) {
            std::unique_lock lock(mutex_);
            hasWork_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
            if (jobs_.empty()) return;
            Job job = std::move(jobs_.front());
            jobs_.pop_front();
            lock.unlock();
            EdgeAnswer answer;
            try {
                answer = handler_(job.request);
            } catch (const std::exception& e) {
                logError(std::string("edge: a handler threw: ") + e.what());
                answer = {edgeAnswer(500, "internal error"), true};
            }
            lock.lock();
            done_.push_back({job.connection, std::move(answer)});
            lock.unlock();
            const std::uint64_t one = 1;
            [[maybe_unused]] const auto ignored = ::write(wakeFd_, &one, sizeof one);
        }
    }

    EdgeHandler handler_;
    int wakeFd_;
    std::mutex mutex_;
    std::condition_variable hasWork_;
    std::deque<Job> jobs_;
    std::vector<Done> done_;
    bool stopping_ = false;
    std::vector<std::thread> threads_;
};

}  // namespace

const char* edgeCloseName(EdgeClose reason) {
    switch (reason) {
        case EdgeClose::IdleTimeout: return "idle_timeout";
        case EdgeClose::HeadTimeout: return "head_timeout";
        case EdgeClose::BodyTimeout: return "body_timeout";
        case EdgeClose::WriteTimeout: return "write_timeout";
        case EdgeClose::Refused: return "refused";
        case EdgeClose::ClientGone: return "client_gone";
    }
    return "unknown";
}

struct ConnectionLoop::Impl {
    // One connection's state: which phase it is in, and that phase's deadline.
    struct Connection {
        enum class Phase { Idle, Head, Body, Handling, Writing, Draining } phase = Phase::Idle;
        int fd = -1;
        Clock::time_point deadline;
        Clock::time_point phaseStart;  // Body, Writing: when the phase began; its deadline moves with its progress
        std::uint64_t progress = 0;    // Body: bytes read of it; Writing: bytes written
        std::string in;              // read ahead, not yet parsed (the start of a pipelined request)
        RequestHeadParser head;
        RequestHead parsedHead;
        std::optional<RequestBodyReader> body;
        std::shared_ptr<BodyFile> bodyFile;  // where body streams, when its route said so; removed if the connection goes first
        std::string out;
        std::size_t sent = 0;
        bool closeAfterWrite = false;
        std::size_t served = 0;
        std::size_t drained = 0;
        std::uint32_t interest = 0;  // the epoll events asked for; 0: not in the epoll set
        std::string peerIp, localIp;
        int peerPort = 0, localPort = 0;
    };
    using Phase = Connection::Phase;

    Impl(const EdgeLimits& limits, EdgeHandler handler, EdgeEvents events)
        : limits(limits), events(std::move(events)), epollFd(::epoll_create1(EPOLL_CLOEXEC)),
          wakeFd(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
          handlers(std::make_unique<HandlerThreads>(limits.handlerThreads, std::move(handler), wakeFd)) {
        if (epollFd < 0 || wakeFd < 0) throw std::runtime_error(std::string("edge: cannot create epoll or eventfd: ") + std::strerror(errno));
        watch(wakeFd, kWakeId, EPOLLIN, EPOLL_CTL_ADD);
    }
    ~Impl() {
        handlers.reset();  // its threads are joined before the descriptors they write to are closed
        for (auto& [id, c] : connections) ::close(c->fd);
        if (listenFd >= 0) ::close(listenFd);
        ::close(wakeFd);
        ::close(epollFd);
    }

    void watch(int fd, std::uint64_t id, std::uint32_t events, int op) {
        epoll_event e{};
        e.events = events;
        e.data.u64 = id;
        ::epoll_ctl(epollFd, op, fd, &e);
    }

    // Asks epoll for `events` on the connection (none: out of the set, so
    // that a hang-up is not reported again and again while it is handled).
    void setInterest(std::uint64_t id, Connection& c, std::uint32_t events) {
        if (events == c.interest) return;
        epoll_event e{};
        e.events = events;
        e.data.u64 = id;
        ::epoll_ctl(epollFd, c.interest == 0 ? EPOLL_CTL_ADD : events == 0 ? EPOLL_CTL_DEL : EPOLL_CTL_MOD, c.fd, &e);
        c.interest = events;
    }

    // --- accepting ---------------------------------------------------------

    void acceptAll() {
        while (connections.size() < limits.maxConnections) {
            sockaddr_storage peer{};
            socklen_t length = sizeof peer;
            const int fd = ::accept4(listenFd, reinterpret_cast<sockaddr*>(&peer), &length, SOCK_NONBLOCK | SOCK_CLOEXEC);
            if (fd < 0) {
                if (errno == EINTR || errno == ECONNABORTED) continue;
                if (errno == EAGAIN || errno == EWOULDBLOCK) return;
                // Out of descriptors or memory: the listening socket stays readable, so
                // retrying at once would spin. Wait a moment with the backlog holding them.
                logWarning(std::string("edge: accept: ") + std::strerror(errno) + "; retrying in 100 ms");
                acceptResumeAt = Clock::now() + std::chrono::milliseconds(100);
                return pauseAccepting(true);
            }
            const int one = 1;
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // else each keep-alive answer stalls ~40 ms
            auto c = std::make_unique<Connection>();
            c->fd = fd;
            describeAddress(peer, length, c->peerIp, c->peerPort);
            sockaddr_storage local{};
            socklen_t localLength = sizeof local;
            if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &localLength) == 0)
                describeAddress(local, localLength, c->localIp, c->localPort);
            c->deadline = Clock::now() + limits.idleTimeout;
            const std::uint64_t id = nextId++;
            setInterest(id, *c, EPOLLIN | EPOLLRDHUP);
            connections.emplace(id, std::move(c));
        }
        // Full: leave the rest in the backlog until a connection closes.
        pauseAccepting(true);
    }

    void pauseAccepting(bool pause) {
        if (listenFd < 0 || acceptPaused == pause) return;
        acceptPaused = pause;
        watch(listenFd, kListenId, pause ? 0u : static_cast<std::uint32_t>(EPOLLIN), EPOLL_CTL_MOD);
    }

    // --- reading -----------------------------------------------------------

    static bool reading(Phase p) { return p == Phase::Idle || p == Phase::Head || p == Phase::Body; }

    void onReadable(std::uint64_t id, Connection& c) {
        if (c.phase == Phase::Draining) return drain(id, c);
        if (!reading(c.phase)) return;
        char chunk[kReadChunk];
        const ssize_t n = ::recv(c.fd, chunk, sizeof chunk, 0);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
            return close(id, c.phase == Phase::Idle ? std::nullopt : std::optional(EdgeClose::ClientGone));
        }
        if (n == 0) return close(id, c.phase == Phase::Idle ? std::nullopt : std::optional(EdgeClose::ClientGone));
        c.in.append(chunk, static_cast<std::size_t>(n));
        parse(id, c);
    }

    // Runs the buffered bytes through the head and body readers, as far as they go.
    void parse(std::uint64_t id, Connection& c) {
        const auto now = Clock::now();
        std::string_view pending(c.in);
        if (c.phase == Phase::Idle || c.phase == Phase::Head) {
            const auto state = c.head.feed(pending);
            // Empty lines between requests (RFC 9112 2.2) leave the connection idle: a head's
            // deadline runs from its first byte, not from a CRLF after the last body.
            if (c.phase == Phase::Idle && c.head.started()) {
                c.phase = Phase::Head;
                c.deadline = now + limits.headTimeout;
            }
            if (state == RequestHeadParser::State::Refused) return refuse(id, c, c.head.refusal());
            if (state == RequestHeadParser::State::Complete) {
                c.parsedHead = c.head.takeHead();
                c.head = RequestHeadParser();  // for the next request of the connection
                std::size_t maxBody = limits.maxBody;
                if (limits.bodyRoute) {
                    auto route = limits.bodyRoute(c.parsedHead);
                    if (auto* refusal = std::get_if<WireRefusal>(&route)) return refuse(id, c, std::move(*refusal));
                    if (auto* streamed = std::get_if<StreamedBody>(&route)) {
                        c.bodyFile = std::move(streamed->file);
                        maxBody = streamed->maxBytes;
                    }
                }
                const auto framing = bodyFramingOf(c.parsedHead, maxBody);
                if (const auto* refusal = std::get_if<WireRefusal>(&framing)) return refuse(id, c, *refusal);
                const BodyFraming f = std::get<BodyFraming>(framing);
                c.body.emplace(f, maxBody, c.bodyFile ? c.bodyFile->fd() : -1);
                c.phase = Phase::Body;
                c.phaseStart = now;
                c.progress = 0;
                c.deadline = now + limits.bodyTimeout;
                // The client waits for this before it sends the body (curl does past 1 KiB).
                // Never to HTTP/1.0, which reads any answer as the final one (RFC 9110 15.2).
                if (c.parsedHead.version == "HTTP/1.1" && expectsContinue(c.parsedHead) &&
                    c.body->state() == RequestBodyReader::State::NeedMore && pending.empty() &&
                    !sendInterim(c, "HTTP/1.1 100 Continue\r\n\r\n"))
                    return close(id, EdgeClose::ClientGone);
            }
        }
        if (c.phase == Phase::Body) {
            const std::size_t before = pending.size();
            const auto state = c.body->feed(pending);
            c.progress += before - pending.size();
            c.deadline = c.phaseStart + limits.bodyTimeout + atRate(c.progress, limits.minBytesPerSecond);
            if (state == RequestBodyReader::State::Refused) return refuse(id, c, c.body->refusal());
            if (state == RequestBodyReader::State::Complete) {
                c.in.erase(0, c.in.size() - pending.size());
                return dispatch(id, c);
            }
        }
        c.in.erase(0, c.in.size() - pending.size());
    }

    // One non-blocking send: false when only part of it went out (the stream would be broken).
    // Nothing sent is fine: the client sends its body after its own wait (curl: 1 s).
    bool sendInterim(Connection& c, std::string_view bytes) {
        const ssize_t n = ::send(c.fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        return n <= 0 ? n == 0 || errno == EAGAIN || errno == EWOULDBLOCK : static_cast<std::size_t>(n) == bytes.size();
    }

    void dispatch(std::uint64_t id, Connection& c) {
        c.phase = Phase::Handling;
        setInterest(id, c, 0);  // a pipelined request waits in the kernel until this one is answered
        EdgeRequest request;
        request.head = std::move(c.parsedHead);
        request.body = c.body->takeBody();
        c.body.reset();
        if (c.bodyFile) c.bodyFile->finish();
        request.bodyFile = std::move(c.bodyFile);
        request.closeAfter = closesAfter(request.head) || stopping || c.served + 1 >= limits.maxRequestsPerConnection;
        request.peerIp = c.peerIp;
        request.peerPort = c.peerPort;
        request.localIp = c.localIp;
        request.localPort = c.localPort;
        handlers->submit(id, std::move(request));
    }

    void refuse(std::uint64_t id, Connection& c, WireRefusal refusal) {  // a copy: it may live in what is reset here
        if (events.refused) events.refused(refusal);
        c.in.clear();
        c.body.reset();
        c.bodyFile.reset();
        startWriting(id, c, edgeAnswer(refusal.status, refusal.error, refusal.headers), true);
    }

    // --- writing -----------------------------------------------------------

    void startWriting(std::uint64_t id, Connection& c, std::string bytes, bool closeAfter) {
        c.out = std::move(bytes);
        c.sent = 0;
        c.closeAfterWrite = closeAfter || stopping;
        c.phase = Phase::Writing;
        c.phaseStart = Clock::now();
        c.deadline = c.phaseStart + limits.writeTimeout;
        writeSome(id, c);
    }

    void writeSome(std::uint64_t id, Connection& c) {
        while (c.sent < c.out.size()) {
            const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n < 0) {
                if (errno == EINTR) continue;
                if (errno == EAGAIN || errno == EWOULDBLOCK) return setInterest(id, c, EPOLLOUT);
                return close(id, EdgeClose::ClientGone);
            }
            c.sent += static_cast<std::size_t>(n);
            c.deadline = c.phaseStart + limits.writeTimeout + atRate(c.sent, limits.minBytesPerSecond);
        }
        std::string().swap(c.out);
        ++c.served;
        if (c.closeAfterWrite || stopping) return startDraining(id, c);
        c.phase = Phase::Idle;
        c.deadline = Clock::now() + limits.idleTimeout;
        setInterest(id, c, EPOLLIN | EPOLLRDHUP);
        if (!c.in.empty()) parse(id, c);  // the next pipelined request was read ahead
    }

    // Half-closes, then reads and drops what the client still sends for a
    // moment, so that closing with unread bytes does not reset the answer just written.
    void startDraining(std::uint64_t id, Connection& c) {
        ::shutdown(c.fd, SHUT_WR);
        c.phase = Phase::Draining;
        c.in.clear();
        c.deadline = Clock::now() + std::chrono::seconds(1);
        setInterest(id, c, EPOLLIN | EPOLLRDHUP);
    }

    void drain(std::uint64_t id, Connection& c) {
        char sink[kReadChunk];
        while (true) {
            const ssize_t n = ::recv(c.fd, sink, sizeof sink, 0);
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
            if (n <= 0 || (c.drained += static_cast<std::size_t>(n)) > 1024 * 1024) return close(id, std::nullopt);
        }
    }

    // --- answers, deadlines, closing ------------------------------------------

    void collectAnswers() {
        std::uint64_t count;
        [[maybe_unused]] const auto ignored = ::read(wakeFd, &count, sizeof count);
        for (auto& done : handlers->takeDone()) {
            const auto it = connections.find(done.connection);
            if (it == connections.end()) continue;
            startWriting(done.connection, *it->second, std::move(done.answer.bytes), done.answer.close);
        }
    }

    // Closes what passed its deadline; returns the time until the next one.
    int expire() {
        const auto now = Clock::now();
        Clock::time_point next = now + std::chrono::seconds(1);
        if (acceptPaused && acceptResumeAt != Clock::time_point{} && !stopping) {
            if (now >= acceptResumeAt) {
                acceptResumeAt = {};
                if (connections.size() < limits.maxConnections) pauseAccepting(false);
            } else {
                next = std::min(next, acceptResumeAt);
            }
        }
        std::vector<std::pair<std::uint64_t, Phase>> late;
        for (const auto& [id, c] : connections) {
            if (c->phase == Phase::Handling) continue;  // bounded by the render deadline, not the client
            if (c->deadline <= now) late.emplace_back(id, c->phase);
            else next = std::min(next, c->deadline);
        }
        for (const auto& [id, phase] : late) {
            Connection& c = *connections.at(id);
            switch (phase) {
                case Phase::Idle:
                    // Half-closed and drained, not reset: a request sent at this very moment
                    // must not turn the answers before it into a connection reset.
                    if (events.closed) events.closed(EdgeClose::IdleTimeout);
                    startDraining(id, c);
                    break;
                case Phase::Head:
                case Phase::Body: {
                    const bool head = phase == Phase::Head;
                    if (events.closed) events.closed(head ? EdgeClose::HeadTimeout : EdgeClose::BodyTimeout);
                    const auto limit = head ? limits.headTimeout : limits.bodyTimeout;
                    c.body.reset();
                    c.bodyFile.reset();
                    c.in.clear();
                    startWriting(id, c,
                                 edgeAnswer(408, std::string(head ? "the request head" : "the request body") +
                                                     " did not arrive in time (" + std::to_string(limit.count()) + " ms" +
                                                     (head ? "" : ", then at least " + std::to_string(limits.minBytesPerSecond / 1024) + " KiB/s") +
                                                     " from its first byte)"),
                                 true);
                    break;
                }
                case Phase::Writing: close(id, EdgeClose::WriteTimeout); break;
                case Phase::Draining: close(id, std::nullopt); break;
                case Phase::Handling: break;
            }
        }
        return static_cast<int>(std::max<long long>(1, std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count() + 1));
    }

    void close(std::uint64_t id, std::optional<EdgeClose> reason) {
        const auto it = connections.find(id);
        if (it == connections.end()) return;
        if (reason && events.closed) events.closed(*reason);
        setInterest(id, *it->second, 0);
        ::close(it->second->fd);
        connections.erase(it);
        if (!stopping) pauseAccepting(false);
    }

    // On stop: no new connections; those already in the backlog are taken
    // first. A connection that has sent nothing gets a moment for its
    // request (it may be on the wire: it connected before the stop), one
    // idle between requests is closed by a half-close and drain, never reset;
    // the rest finish the request they are in.
    void beginStopping() {
        stopping = true;
        if (listenFd >= 0) {
            acceptPaused = false;
            const std::size_t saved = limits.maxConnections;
            limits.maxConnections = std::numeric_limits<std::size_t>::max();
            acceptAll();
            limits.maxConnections = saved;
            ::epoll_ctl(epollFd, EPOLL_CTL_DEL, listenFd, nullptr);
            ::close(listenFd);
            listenFd = -1;
        }
        const auto grace = Clock::now() + std::min<std::chrono::milliseconds>(limits.idleTimeout, std::chrono::milliseconds(1000));
        std::vector<std::uint64_t> idle;
        for (const auto& [id, c] : connections)
            if (c->phase == Phase::Idle) idle.push_back(id);
        for (const auto id : idle) {
            // What is already in the kernel is a request like any other: read it first.
            if (const auto it = connections.find(id); it != connections.end()) onReadable(id, *it->second);
            const auto it = connections.find(id);
            if (it == connections.end() || it->second->phase != Phase::Idle || it->second->head.started()) continue;
            Connection& c = *it->second;
            if (c.served == 0) c.deadline = std::min(c.deadline, grace);
            else startDraining(id, c);
        }
    }

    void onEvent(const epoll_event& e) {
        // Copies: epoll_event is packed, so its members may not be bound to references.
        const std::uint64_t id = e.data.u64;
        const std::uint32_t events = e.events;
        if (id == kWakeId) return collectAnswers();
        if (id == kListenId) return acceptAll();
        const auto it = connections.find(id);
        if (it == connections.end()) return;
        Connection& c = *it->second;
        if (c.phase == Phase::Writing && (events & (EPOLLOUT | EPOLLERR | EPOLLHUP))) return writeSome(id, c);
        if (events & (EPOLLIN | EPOLLRDHUP | EPOLLERR | EPOLLHUP)) onReadable(id, c);
    }

    EdgeLimits limits;
    EdgeEvents events;
    int epollFd, wakeFd;
    int listenFd = -1;
    bool acceptPaused = false;
    bool stopping = false;
    std::atomic<bool> stopRequested{false};
    std::uint64_t nextId = 2;
    std::unordered_map<std::uint64_t, std::unique_ptr<Connection>> connections;
    std::unique_ptr<HandlerThreads> handlers;  // reset first in ~Impl: its threads stop before the rest goes
    Clock::time_point acceptResumeAt{};          // after accept failed for want of descriptors or memory
};

ConnectionLoop::ConnectionLoop(EdgeLimits limits, EdgeHandler handler, EdgeEvents events) : limits_(limits) {
    const std::size_t descriptors = raiseOpenFileLimit();
    if (limits_.maxConnections + 64 > descriptors) {
        limits_.maxConnections = descriptors > 128 ? descriptors - 64 : 64;
        logWarning("edge: the open-file limit allows " + std::to_string(limits_.maxConnections) + " connections, not " +
                   std::to_string(limits.maxConnections) + " (raise ulimit -n)");
    }
    impl_ = std::make_unique<Impl>(limits_, std::move(handler), std::move(events));
}

ConnectionLoop::~ConnectionLoop() = default;

int ConnectionLoop::bind(const std::string& host, int port) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string service = std::to_string(port);
    if (::getaddrinfo(host.c_str(), service.c_str(), &hints, &found) != 0 || !found)
        throw std::runtime_error("cannot listen on " + host + ": not an address or name of this machine; pick another with --host");
    std::string why = "no address";
    int fd = -1;
    for (addrinfo* a = found; a && fd < 0; a = a->ai_next) {
        fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) continue;
        const int one = 1;
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        // A burst of connects must not overflow the backlog: dropped SYNs are retried only after a second.
        if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 1024) != 0) {
            why = std::strerror(errno);
            ::close(fd);
            fd = -1;
        }
    }
    ::freeaddrinfo(found);
    if (fd < 0)
        throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + " (" + why +
                                 "; in use, or not an address of this machine); pick another with --port");
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
    std::string ip;
    int boundPort = port;
    describeAddress(bound, length, ip, boundPort);
    impl_->listenFd = fd;
    impl_->watch(fd, kListenId, EPOLLIN, EPOLL_CTL_ADD);
    return boundPort;
}

void ConnectionLoop::run() {
    Impl& s = *impl_;
    if (s.listenFd < 0) throw std::logic_error("ConnectionLoop::run before bind");
    running_ = true;
    epoll_event events[256];
    while (!(s.stopping && s.connections.empty())) {
        if (s.stopRequested.load() && !s.stopping) s.beginStopping();
        const int timeout = s.expire();
        const int n = ::epoll_wait(s.epollFd, events, 256, std::min(timeout, 50));
        if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("edge: epoll_wait: ") + std::strerror(errno));
        for (int i = 0; i < n; ++i) s.onEvent(events[i]);
    }
    running_ = false;
}

void ConnectionLoop::stop() { impl_->stopRequested = true; }

}  // namespace glserve
