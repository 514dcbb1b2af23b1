#include "metrics.h"

#include <sstream>

namespace glserve {
namespace {

constexpr const char* kStageNames[] = {"queue", "render", "resolve", "readback", "encode", "total"};

}  // namespace

void Metrics::countRequest(const std::string& route, int status) {
    const std::lock_guard lock(mutex_);
    ++requests_[{route, status}];
}

void Metrics::observe(Stage stage, double milliseconds) {
    const std::lock_guard lock(mutex_);
    Histogram& h = stages_[static_cast<std::size_t>(stage)];
    for (std::size_t i = 0; i < kBucketsMs.size(); ++i) {
        if (milliseconds <= kBucketsMs[i]) {
            ++h.buckets[i];
            break;
        }
    }
    ++h.count;
    h.sumMs += milliseconds;
}

void Metrics::countFrame() {
    const std::lock_guard lock(mutex_);
    ++frames_;
}

std::string Metrics::render(std::size_t queueDepth, int queueCapacity, int workers) const {
    const std::lock_guard lock(mutex_);
    std::ostringstream out;
    out << "# HELP glserve_requests_total HTTP requests by route and status.\n"
        << "# TYPE glserve_requests_total counter\n";
    for (const auto& [key, count] : requests_)
        out << "glserve_requests_total{route=\"" << key.first << "\",status=\"" << key.second << "\"} " << count << "\n";
    out << "# HELP glserve_stage_seconds Time per render stage (queue, render, resolve, readback, encode, total).\n"
        << "# TYPE glserve_stage_seconds histogram\n";
    for (std::size_t s = 0; s < stages_.size(); ++s) {
        const Histogram& h = stages_[s];
        std::uint64_t cumulative = 0;
        for (std::size_t i = 0; i < kBucketsMs.size(); ++i) {
            cumulative += h.buckets[i];
            out << "glserve_stage_seconds_bucket{stage=\"" << kStageNames[s] << "\",le=\"" << kBucketsMs[i] / 1000.0
                << "\"} " << cumulative << "\n";
        }
        out << "glserve_stage_seconds_bucket{stage=\"" << kStageNames[s] << "\",le=\"+Inf\"} " << h.count << "\n"
            << "glserve_stage_seconds_sum{stage=\"" << kStageNames[s] << "\"} " << h.sumMs / 1000.0 << "\n"
            << "glserve_stage_seconds_count{stage=\"" << kStageNames[s] << "\"} " << h.count << "\n";
    }
    out << "# HELP glserve_frames_rendered_total Frames rendered and encoded.\n"
        << "# TYPE glserve_frames_rendered_total counter\n"
        << "glserve_frames_rendered_total " << frames_ << "\n"
        << "# HELP glserve_queue_depth Renders waiting for a GL worker.\n"
        << "# TYPE glserve_queue_depth gauge\n"
        << "glserve_queue_depth " << queueDepth << "\n"
        << "# HELP glserve_queue_capacity Renders that may wait before 503.\n"
        << "# TYPE glserve_queue_capacity gauge\n"
        << "glserve_queue_capacity " << queueCapacity << "\n"
        << "# HELP glserve_workers GL worker threads.\n"
        << "# TYPE glserve_workers gauge\n"
        << "glserve_workers " << workers << "\n";
    return out.str();
}

}  // namespace glserve
