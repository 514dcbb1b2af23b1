#include "target_cache.h"

namespace glserve {

TargetCache::TargetCache(std::size_t maxTargets, std::size_t maxBytes)
    : maxTargets_(maxTargets < 1 ? 1 : maxTargets), maxBytes_(maxBytes) {}

OffscreenTarget& TargetCache::acquire(int width, int height, int samples, bool floatColor, Antialiasing method) {
    if (floatColor) method = Antialiasing::Msaa;  // as OffscreenTarget does
    for (auto it = targets_.begin(); it != targets_.end(); ++it)
        if (it->width() == width && it->height() == height && it->samples() == samples &&
            it->floatColor() == floatColor && it->method() == method) {
            targets_.splice(targets_.begin(), targets_, it);
            return targets_.front();
        }
    // Make room first, so that the old storage is freed before the new is allocated.
    while (targets_.size() >= maxTargets_) targets_.pop_back();
    targets_.emplace_front(width, height, samples, floatColor, method);
    ++allocations_;
    evictBeyondBudget();
    return targets_.front();
}

void TargetCache::evictBeyondBudget() {
    std::size_t bytes = 0;
    for (auto it = targets_.begin(); it != targets_.end(); ++it) {
        bytes += it->bytes();
        if (it != targets_.begin() && bytes - targets_.front().bytes() > maxBytes_) {
            targets_.erase(it, targets_.end());
            return;
        }
    }
}

}  // namespace glserve
