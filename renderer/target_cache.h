// A few render targets kept by size, sample count, format and anti-aliasing method, so switching quality does not reallocate.
#pragma once

#include <cstddef>
#include <list>

#include "offscreen_target.h"

namespace glserve {

class TargetCache {
public:
    // Keeps at most `maxTargets` targets and, beyond the one just asked for,
    // at most `maxBytes` of their storage; the least recently used go first.
    explicit TargetCache(std::size_t maxTargets = 4, std::size_t maxBytes = std::size_t{256} << 20);

    // The target for this shape: a kept one, or a new one (which may evict others).
    OffscreenTarget& acquire(int width, int height, int samples, bool floatColor,
                             Antialiasing method = Antialiasing::Msaa);

    std::size_t size() const { return targets_.size(); }
    // Targets allocated since construction: what a quality switch must not add to.
    long allocations() const { return allocations_; }
    void clear() { targets_.clear(); }

private:
    void evictBeyondBudget();

    std::size_t maxTargets_, maxBytes_;
    std::list<OffscreenTarget> targets_;  // most recently used first
    long allocations_ = 0;
};

}  // namespace glserve
