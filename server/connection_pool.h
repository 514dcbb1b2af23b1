// The HTTP connection threads: a fixed pool with a cap on connections waiting for one.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <httplib.h>

namespace glserve {

// cpp-httplib gives each accepted connection to a task queue; its own
// ThreadPool queues without bound, so a connection flood grows memory until
// the process collapses. This one holds at most `maxWaiting` connections
// beyond its threads; past that, the accept loop waits, further connections
// stay in the kernel's backlog and then are refused there.
class ConnectionPool : public httplib::TaskQueue {
public:
    ConnectionPool(std::size_t threads, std::size_t maxWaiting);
    ~ConnectionPool() override;

    void enqueue(std::function<void()> connection) override;
    void shutdown() override;

private:
    void work();

    const std::size_t maxWaiting_;
    std::mutex mutex_;
    std::condition_variable hasWork_, hasRoom_;
    std::deque<std::function<void()>> waiting_;
    bool stopping_ = false;
    std::vector<std::thread> threads_;
};

}  // namespace glserve
