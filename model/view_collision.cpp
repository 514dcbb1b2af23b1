#include "view_collision.h"

#include <algorithm>

namespace glserve {
namespace {

// Outside the bounding sphere by more than the near distance, whatever the
// offset (the eye is at least `distance` from the centre): where settling starts.
double clearDistance(const Bounds& bounds) { return std::max(bounds.radius(), 1e-9) * 1.05 + nearDistance(bounds); }

// A pan stops a little outside the near distance: the settle that follows
// runs along the eye's axis, and were the pan's stop exactly at the near
// distance, that path would graze the very surface the pan stopped at.
double panClearance(const Bounds& bounds) { return nearDistance(bounds) * (1.0 + 1e-4); }

}  // namespace

double nearDistance(const Bounds& bounds) { return std::max(bounds.radius(), 1e-9) * 1e-3; }

DistanceRange collidingDistanceRange(const Bounds& bounds) { return {nearDistance(bounds), distanceRange(bounds).max}; }

View settleView(View view, const Bounds& bounds, const SurfaceBvh& surface) {
    const double outside = clearDistance(bounds);
    if (surface.empty() || view.distance >= outside) return view;
    View start = view;
    start.distance = outside;
    const double t = surface.sweep(eyePosition(start, bounds), eyePosition(view, bounds), nearDistance(bounds));
    // A view that already stops at the surface comes back as it is, not a
    // rounding away from itself: settling is idempotent, so X-View is too.
    if ((1.0 - t) * (outside - view.distance) <= nearDistance(bounds) * 1e-9) return view;
    view.distance = outside + (view.distance - outside) * t;
    return view;
}

View panWithCollision(const View& view, double dxPixels, double dyPixels, int heightPixels, const Bounds& bounds,
                      const SurfaceBvh& surface) {
    if (dxPixels == 0.0 && dyPixels == 0.0) return view;
    View panned = applyPan(view, dxPixels, dyPixels, heightPixels);
    const double t = surface.sweep(eyePosition(view, bounds), eyePosition(panned, bounds), panClearance(bounds));
    panned.offset = view.offset + (panned.offset - view.offset) * t;
    return panned;
}

}  // namespace glserve
