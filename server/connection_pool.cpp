#include "connection_pool.h"

namespace glserve {

ConnectionPool::ConnectionPool(std::size_t threads, std::size_t maxWaiting) : maxWaiting_(maxWaiting) {
    for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back(&ConnectionPool::work, this);
}

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::enqueue(std::function<void()> connection) {
    std::unique_lock lock(mutex_);
    hasRoom_.wait(lock, [this] { return stopping_ || waiting_.size() < maxWaiting_; });
    waiting_.push_back(std::move(connection));  // even when stopping: it closes its socket when run
    lock.unlock();
    hasWork_.notify_one();
}

void ConnectionPool::shutdown() {
    {
        const std::lock_guard lock(mutex_);
        if (stopping_ && threads_.empty()) return;
        stopping_ = true;
    }
    hasWork_.notify_all();
    hasRoom_.notify_all();
    for (auto& t : threads_)
        if (t.joinable()) t.join();
    threads_.clear();
}

void ConnectionPool::work() {
    while (true) {
        std::unique_lock lock(mutex_);
        hasWork_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
        if (waiting_.empty()) return;  // stopping, and every accepted connection served
        auto connection = std::move(waiting_.front());
        waiting_.pop_front();
        lock.unlock();
        hasRoom_.notify_one();
        connection();
    }
}

}  // namespace glserve
