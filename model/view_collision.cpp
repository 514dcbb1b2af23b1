#include "view_collision.h"

#include <algorithm>

namespace glserve {
namespace {

// Outside the bounding sphere by more than the near distance, whatever the
// offset (the eye is at least `distance` from the centre): where settling starts.
double clearDistance(const Bounds& bounds) { return std::max(bounds.radius(), 1e-9) * 1.05 + nearDistance(bounds); }

}  // namespace

double nearDistance(const Bounds& bounds) { return std::max(bounds.radius(), 1e-9) * 1e-3; }

DistanceRange collidingDistanceRange(const Bounds& bounds) { return {nearDistance(bounds), distanceRange(bounds).max}; }

View settleView(View view, const Bounds& bounds, const SurfaceBvh& surface) {
    const double outside = clearDistance(bounds);
    if (surface.empty() || view.distance >= outside) return view;
    View start = view;
    start.distance = outside;
    const double t = surface.sweep(eyePosition(start, bounds), eyePosition(view, bounds), nearDistance(bounds));
    view.distance = outside + (view.distance - outside) * t;
    return view;
}

View panWithCollision(const View& view, double dxPixels, double dyPixels, int heightPixels, const Bounds& bounds,
                      const SurfaceBvh& surface) {
    View panned = applyPan(view, dxPixels, dyPixels, heightPixels);
    const double t = surface.sweep(eyePosition(view, bounds), eyePosition(panned, bounds), nearDistance(bounds));
    panned.offset = view.offset + (panned.offset - view.offset) * t;
    return panned;
}

}  // namespace glserve
