// The camera against a model's surface: zoom, pan and turns that never bring the eye within the near distance of it.
#pragma once

#include "camera.h"
#include "surface_bvh.h"

namespace glserve {

// How close the eye may come to a model's surface: a thousandth of its bounding radius.
double nearDistance(const Bounds& bounds);

// With a surface to stop the eye, the distance to the centre may go below
// the bounding sphere, down to the near distance.
DistanceRange collidingDistanceRange(const Bounds& bounds);

// The eye slides in along its own axis from outside the bounding sphere
// toward `view.distance` and stops where it first comes within nearDistance
// of the surface: a view it can reach is returned as it is, one behind or
// inside a surface comes back with the distance where it stopped. Every view
// so settled is reachable from outside without touching the surface, so the
// eye is never inside the model; settling a settled view changes nothing.
// (A pan that slides the eye under an overhang is brought out in front of it.)
View settleView(View view, const Bounds& bounds, const SurfaceBvh& surface);

// applyPan from a settled view, stopped where the eye would come within
// (1 + 1e-4) times nearDistance of the surface; it slides along a surface
// it touches, or leaves it, freely.
View panWithCollision(const View& view, double dxPixels, double dyPixels, int heightPixels, const Bounds& bounds,
                      const SurfaceBvh& surface);

}  // namespace glserve
