#include "render_pool.h"

#include "log.h"

namespace glserve {
namespace {

double millisecondsBetween(RenderPool::Clock::time_point from, RenderPool::Clock::time_point to) {
    return std::chrono::duration<double, std::milli>(to - from).count();
}

RenderOutcome failure(std::string why) {
    RenderOutcome outcome;
    outcome.status = RenderOutcome::Status::Failed;
    outcome.error = std::move(why);
    return outcome;
}

constexpr const char* kNoWorkers = "no GL worker is left: their contexts could not be rebuilt (see the server log); restart it";

RenderOutcome noWorkers() {
    RenderOutcome outcome;
    outcome.status = RenderOutcome::Status::Unavailable;
    outcome.error = kNoWorkers;
    return outcome;
}

std::future<RenderOutcome> noWorkersNow() {
    std::promise<RenderOutcome> promise;
    promise.set_value(noWorkers());
    return promise.get_future();
}

}  // namespace

RenderPool::RenderPool(std::shared_ptr<EglDisplay> display, std::vector<const Model*> models, int workers, int capacity,
                       int faultEvery, bool faultRebuild, std::uint64_t residentBudget)
    : display_(std::move(display)), models_(std::move(models)), capacity_(capacity), faultEvery_(faultEvery),
      faultRebuild_(faultRebuild), residentBudget_(residentBudget) {
    if (workers > 1) sibling_ = EglDisplay::openSibling(*display_);
    for (int i = 0; i < workers; ++i) {
        std::promise<void> ready;
        auto started = ready.get_future();
        threads_.emplace_back(&RenderPool::workerLoop, this, i, std::move(ready));
        try {
            started.get();  // one at a time: start-up failures surface here, in order
        } catch (...) {
            shutdown();
            throw;
        }
    }
}

RenderPool::~RenderPool() { shutdown(); }

std::optional<std::future<RenderOutcome>> RenderPool::submit(const FrameSpec& frame, Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    if (alive_.load() == 0 && !stopping_) return noWorkersNow();
    if (stopping_ || queue_.size() >= static_cast<std::size_t>(capacity_)) return std::nullopt;
    Job& job = queue_.emplace_back(Job{frame, Clock::now(), deadline, {}});
    auto future = job.promise.get_future();
    lock.unlock();
    wake_.notify_one();
    return future;
}

void RenderPool::shutdown() {
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_)
        if (t.joinable()) t.join();
}

void RenderPool::retire() {
    const std::lock_guard lock(mutex_);
    if (--alive_ > 0) return;
    for (Job& job : queue_) job.promise.set_value(noWorkers());
    queue_.clear();
}

void RenderPool::recycle(Image image) {
    const std::lock_guard lock(mutex_);
    // A few suffice: one per worker plus the frames being encoded right now.
    if (spareImages_.size() < threads_.size() + 2) spareImages_.push_back(std::move(image));
}

std::size_t RenderPool::queueDepth() const {
    const std::lock_guard lock(mutex_);
    return queue_.size();
}

RenderOutcome RenderPool::run(Renderer& renderer, Job& job, Image reuse) {
    RenderOutcome outcome;
    const auto now = Clock::now();
    outcome.queueMs = millisecondsBetween(job.queuedAt, now);
    if (now > job.deadline) {
        outcome.status = RenderOutcome::Status::Expired;
        outcome.error = "the request waited " + std::to_string(static_cast<long>(outcome.queueMs)) +
                        " ms for a GL worker, past its deadline; retry";
        return outcome;
    }
    if (faultEvery_ > 0 && ++rendersStarted_ % faultEvery_ == 0)
        throw gl::GlError("injected fault (--fault-every): the GL context is lost");
    try {
        outcome.frame = renderer.render(job.frame, std::move(reuse));
        outcome.status = RenderOutcome::Status::Rendered;
    } catch (const RenderError& e) {
        outcome.status = RenderOutcome::Status::Invalid;
        outcome.error = e.what();
        outcome.field = e.field;
    }
    return outcome;
}

// Odd workers take the sibling display when there is one (render_pool.h),
// unless its renderer is not worker 0's: every worker must give the same bytes.
std::unique_ptr<Renderer> RenderPool::makeRenderer(int index) {
    auto renderer = makeRendererOn(index);
    renderer->setResidentBudget(residentBudget_);
    return renderer;
}

std::unique_ptr<Renderer> RenderPool::makeRendererOn(int index) {
    if (index % 2 == 1 && sibling_ && siblingMatches_) {
        try {
            auto renderer = std::make_unique<Renderer>(sibling_, models_);
            if (renderer->context().glRenderer() == glRenderer_) {
                logInfo("worker " + std::to_string(index) + ": " + sibling_->description() +
                        ", a rasterizer of its own beside " + display_->description());
                return renderer;
            }
            logWarning("worker " + std::to_string(index) + ": " + sibling_->description() + " is " +
                       renderer->context().glRenderer() + ", not " + glRenderer_ + "; it shares " + display_->description());
        } catch (const std::exception& e) {
            logWarning("worker " + std::to_string(index) + ": " + sibling_->description() + " failed (" + e.what() +
                       "); it shares " + display_->description());
        }
        siblingMatches_ = false;
    }
    return std::make_unique<Renderer>(display_, models_);
}

void RenderPool::workerLoop(int index, std::promise<void> ready) {
    std::unique_ptr<Renderer> renderer;
    try {
        renderer = makeRenderer(index);
        if (index == 0) {
            glRenderer_ = renderer->context().glRenderer();
            glVersion_ = renderer->context().glVersion();
        }
        ++alive_;
        ready.set_value();
    } catch (...) {
        ready.set_exception(std::current_exception());
        return;
    }
    while (true) {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, and nothing left to render
        Job job = std::move(queue_.front());
        queue_.pop_front();
        Image reuse;
        if (!spareImages_.empty()) {
            reuse = std::move(spareImages_.back());
            spareImages_.pop_back();
        }
        lock.unlock();
        try {
            job.promise.set_value(run(*renderer, job, std::move(reuse)));
        } catch (const std::exception& e) {
            // A GL failure leaves the context in doubt: answer this request,
            // then rebuild the context so the next one is served.
            job.promise.set_value(failure(std::string("render failed: ") + e.what()));
            logError("worker " + std::to_string(index) + ": " + e.what() + "; rebuilding its GL context");
            try {
                renderer.reset();
                if (faultRebuild_) throw GlContextError("injected fault (--fault-rebuild): the context cannot be made again");
                renderer = makeRenderer(index);
            } catch (const std::exception& again) {
                logError("worker " + std::to_string(index) + ": cannot rebuild its context: " + again.what() + "; it retires");
                retire();
                return;
            }
        }
    }
}

}  // namespace glserve
