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

void Metrics::countConnectionClosed(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    ++connectionsClosed_[reason];
}

void Metrics::countDraw(std::size_t triangles, int culled, const std::vector<int>& primitivesByLevel) {
    const std::lock_guard lock(mutex_);
    triangles_ += triangles;
    culled_ += static_cast<std::uint64_t>(culled);
    if (lodPrimitives_.size() < primitivesByLevel.size()) lodPrimitives_.resize(primitivesByLevel.size(), 0);
    for (std::size_t level = 0; level < primitivesByLevel.size(); ++level)
        lodPrimitives_[level] += static_cast<std::uint64_t>(primitivesByLevel[level]);
}

std::string Metrics::render(std::size_t queueDepth, int queueCapacity, int workers) const {
    const std::lock_guard lock(mutex_);
    std::ostringstream out;
    out << "# HELP glserve_requests_total HTTP requests by route and status.\n"
        << "# TYPE glserve_requests_total counter\n";
    for (const auto& [key, count] : requests_)
        out << "glserve_requests_total{route=\"" << key.first << "\",status=\"" << key.second << "\"} " << count << "\n";
    out << "# HELP glserve_connections_closed_total Connections the server closed on its own, by reason "
           "(idle_timeout, head_timeout, body_timeout, write_timeout, refused, client_gone).\n"
        << "# TYPE glserve_connections_closed_total counter\n";
    for (const auto& [reason, count] : connectionsClosed_)
        out << "glserve_connections_closed_total{reason=\"" << reason << "\"} " << count << "\n";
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
        << "# HELP glserve_triangles_drawn_total Triangles submitted to GL, after level of detail and culling.\n"
        << "# TYPE glserve_triangles_drawn_total counter\n"
        << "glserve_triangles_drawn_total " << triangles_ << "\n"
        << "# HELP glserve_primitives_culled_total Model primitives skipped: bounding sphere outside the frustum.\n"
        << "# TYPE glserve_primitives_culled_total counter\n"
        << "glserve_primitives_culled_total " << culled_ << "\n"
        << "# HELP glserve_lod_primitives_total Model primitives drawn, by level of detail (0: full).\n"
        << "# TYPE glserve_lod_primitives_total counter\n";
    for (std::size_t level = 0; level < lodPrimitives_.size(); ++level)
        out << "glserve_lod_primitives_total{level=\"" << level << "\"} " << lodPrimitives_[level] << "\n";
    out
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
