#include "render_request.h"

#include <algorithm>
#include <cmath>

#include "model/view_collision.h"

namespace glserve {

View resultingView(const RenderRequest& request, const Model& model) {
    const Bounds& bounds = model.bounds;
    const SurfaceBvh* surface = &model.surface;
    View start = request.view;
    if (model.framed && !request.distanceGiven) start.distance = framingDistance(bounds, start.fovDegrees);
    if (surface->empty()) {
        View view = clampView(start, bounds, request.width, request.height);
        view = applyDrag(view, request.change.rotateDx, request.change.rotateDy);
        view = applyPan(view, request.change.panDx, request.change.panDy, request.height);
        view = applyZoom(view, request.change.zoom, distanceRange(bounds));
        return clampView(view, bounds, request.width, request.height);
    }
    // Settled after every step, so each one starts from a view the eye can
    // reach from outside; the turn may swing the eye behind a surface, the
    // settle then pulls it back along its axis.
    const DistanceRange range = collidingDistanceRange(bounds);
    View view = settleView(clampView(start, bounds, request.width, request.height, range), bounds, *surface);
    // Applied even when zero, as for the house: its renormalization is part
    // of what makes a view sent back come back bit for bit.
    view = settleView(applyDrag(view, request.change.rotateDx, request.change.rotateDy), bounds, *surface);
    view = panWithCollision(view, request.change.panDx, request.change.panDy, request.height, bounds, *surface);
    view = applyZoom(view, request.change.zoom, range);
    // Settled last whatever came before, so that every view returned has a
    // clear line in from outside along its axis: sent back as `view`, it
    // settles to itself (the same bytes), and it cannot be inside the model.
    return settleView(clampView(view, bounds, request.width, request.height, range), bounds, *surface);
}

FrameSpec frameSpecFor(const RenderRequest& request, const View& view, const Model& model, int index) {
    const Bounds& bounds = model.bounds;
    const SurfaceBvh* surface = &model.surface;
    FrameSpec frame;
    frame.width = request.width;
    frame.height = request.height;
    std::optional<double> surfaceDistance;
    // A resolved view keeps the near distance from the surface, which is all a
    // lower bound cut short by its budget may know (the centre of a dome).
    if (!surface->empty())
        surfaceDistance = std::max(surface->distanceLowerBound(eyePosition(view, bounds)), nearDistance(bounds) * (1.0 - 1e-6));
    frame.camera = cameraMatrices(view, bounds, static_cast<double>(request.width) / request.height, surfaceDistance);
    frame.light = request.light;
    if (request.materialGiven) frame.material = request.material;
    // Without a "texture", or with "model", each material's own (the house's: brick).
    if (request.textureGiven && !request.textureFromModel) frame.texture = request.texture;
    frame.model = index;
    frame.shading = request.shading;
    frame.filter = request.filter;
    frame.antialiasing = request.antialiasing;
    frame.msaaSamples = request.msaa;
    frame.background = request.background;
    frame.lod.maxPixelError = request.lod.maxPixelError;
    frame.lod.level = request.lod.level;
    return frame;
}

}  // namespace glserve
