// Prometheus counters and histograms for the service: requests, stage latencies, frames.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace glserve {

class Metrics {
public:
    enum class Stage { Queue, Render, Resolve, Readback, Encode, Total };

    void countRequest(const std::string& route, int status);
    void observe(Stage stage, double milliseconds);
    void countFrame();
    // A connection the edge closed on its own (a deadline passed, a refusal, the client gone mid-request).
    void countConnectionClosed(const std::string& reason);
    // A model frame's draw (renderer's DrawStats): triangles submitted,
    // primitives culled, and primitives drawn at each level of detail.
    void countDraw(std::size_t triangles, int culled, const std::vector<int>& primitivesByLevel);

    // The exposition text; `queueDepth` is sampled by the caller at scrape time.
    std::string render(std::size_t queueDepth, int queueCapacity, int workers) const;

private:
    static constexpr std::array<double, 14> kBucketsMs = {0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
    struct Histogram {
        std::array<std::uint64_t, kBucketsMs.size()> buckets{};  // non-cumulative here, summed on output
        std::uint64_t count = 0;
        double sumMs = 0.0;
    };

    mutable std::mutex mutex_;
    std::map<std::pair<std::string, int>, std::uint64_t> requests_;
    std::array<Histogram, 6> stages_;
    std::map<std::string, std::uint64_t> connectionsClosed_;
    std::uint64_t frames_ = 0;
    std::uint64_t triangles_ = 0, culled_ = 0;
    std::vector<std::uint64_t> lodPrimitives_;  // by level
};

}  // namespace glserve
