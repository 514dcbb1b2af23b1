// GL worker threads, each with its own context and uploaded scene, fed by one bounded queue.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "model/frame_spec.h"
#include "renderer/gl_context.h"
#include "model/model.h"
#include "renderer/renderer.h"

namespace glserve {

struct RenderOutcome {
    // Unavailable: no worker is left to render (each context failed to be rebuilt).
    enum class Status { Rendered, Expired, Invalid, Failed, Unavailable };
    Status status = Status::Failed;
    RenderedFrame frame;  // valid when Rendered
    std::string error;    // why, when not Rendered (for Failed: internal, for the log only)
    std::string field;    // the frame field at fault, when Invalid
    double queueMs = 0.0; // time spent waiting for a worker
};

class RenderPool {
public:
    using Clock = std::chrono::steady_clock;

    // Starts `workers` threads and waits until each has its context and
    // models (throws the first start-up failure). `models` (uploaded by each
    // worker to its context, FrameSpec::model indexes them) must outlive the pool.
    // Test hooks: `faultEvery`, every Nth render throws as a lost GL context
    // would; `faultRebuild`, rebuilding the context after it throws too.
    // `residentBudget`: the GPU bytes each worker's uploaded models (FrameSpec::stored) may hold (Renderer::setResidentBudget).
    RenderPool(std::shared_ptr<EglDisplay> display, std::vector<const Model*> models, int workers, int capacity,
               int faultEvery = 0, bool faultRebuild = false, std::uint64_t residentBudget = 1ull << 30);
    ~RenderPool();
    RenderPool(const RenderPool&) = delete;
    RenderPool& operator=(const RenderPool&) = delete;

    // Queues a frame; nullopt at once when the queue is full (the caller answers 503).
    std::optional<std::future<RenderOutcome>> submit(const FrameSpec& frame, Clock::time_point deadline);

    // Hands a spent frame's image back, so that the next readback of that size reuses its buffer.
    void recycle(Image image);

    // Renders everything already queued, then stops the workers.
    void shutdown();

    std::size_t queueDepth() const;
    int capacity() const { return capacity_; }
    int workers() const { return static_cast<int>(threads_.size()); }
    // Workers still able to render (one whose context cannot be rebuilt retires).
    int aliveWorkers() const { return alive_.load(); }
    // EGL displays the workers render on: 2 where odd workers have the sibling (a rasterizer of their own).
    int displaysInUse() const { return workers() > 1 && sibling_ && siblingMatches_ ? 2 : 1; }
    const std::string& glRenderer() const { return glRenderer_; }
    const std::string& glVersion() const { return glVersion_; }

private:
    struct Job {
        FrameSpec frame;
        Clock::time_point queuedAt, deadline;
        std::promise<RenderOutcome> promise;
    };

    void workerLoop(int index, std::promise<void> ready);
    // A worker whose context cannot be rebuilt leaves; the last one to leave
    // fails what is queued, so that no request waits for a render that cannot come.
    void retire();
    RenderOutcome run(Renderer& renderer, Job& job, Image reuse);
    std::unique_ptr<Renderer> makeRenderer(int index);
    std::unique_ptr<Renderer> makeRendererOn(int index);  // on the display its index gives it

    std::shared_ptr<EglDisplay> display_;
    // On llvmpipe, workers on one display rasterize in turn; odd workers use
    // this second display (EglDisplay::openSibling) so two render at once.
    std::shared_ptr<EglDisplay> sibling_;  // set before the workers start, never changed
    std::atomic<bool> siblingMatches_{true};
    const std::vector<const Model*> models_;
    const int capacity_;
    const int faultEvery_;
    const bool faultRebuild_;
    const std::uint64_t residentBudget_;
    std::atomic<long> rendersStarted_{0};
    std::atomic<int> alive_{0};
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Job> queue_;
    std::vector<Image> spareImages_;  // frame buffers to reuse, at most workers + 2
    bool stopping_ = false;
    std::vector<std::thread> threads_;
    std::string glRenderer_, glVersion_;
};

}  // namespace glserve
