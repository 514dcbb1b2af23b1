// Admission for expensive encodes: a bounded number of heavy encodes at once, the rest 503 before they render.
#pragma once

#include <atomic>
#include <optional>

#include "render_request.h"

namespace glserve {

// The encode time a request's options cost per megapixel on one core of the
// machines this was measured on (bench/results/png.md, png_fast.md,
// formats.md), rounded up. A guess, not a promise: it decides only which lane
// a request takes.
double estimatedEncodeMs(const RenderRequest& request);

// Encoding runs on the HTTP threads, outside the render queue and its
// deadline. Cheap encodes (the default ones are ~1 ms) pass freely; a request
// whose estimate exceeds heavyMs must hold one of `heavySlots` tickets from
// before its render until its encode ends, so that a burst of level-9 2048x2048
// frames takes at most that many cores and the render queue is never filled
// with frames whose encodes would then queue for seconds.
class EncodeGate {
public:
    EncodeGate(int heavySlots, double heavyMs);

    class Ticket {
    public:
        Ticket() = default;
        Ticket(Ticket&& other) noexcept;
        Ticket& operator=(Ticket&& other) noexcept;
        Ticket(const Ticket&) = delete;
        Ticket& operator=(const Ticket&) = delete;
        ~Ticket();

    private:
        friend class EncodeGate;
        explicit Ticket(std::atomic<int>* inUse) : inUse_(inUse) {}
        std::atomic<int>* inUse_ = nullptr;
    };

    // A ticket (empty for a cheap request), or nothing when every heavy slot is taken.
    std::optional<Ticket> admit(const RenderRequest& request);

    bool isHeavy(const RenderRequest& request) const { return estimatedEncodeMs(request) > heavyMs_; }
    int heavySlots() const { return heavySlots_; }
    int heavyInUse() const { return inUse_.load(); }

private:
    const int heavySlots_;
    const double heavyMs_;
    std::atomic<int> inUse_{0};
};

}  // namespace glserve
