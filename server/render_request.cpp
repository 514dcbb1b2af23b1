#include "render_request.h"

namespace glserve {

View resultingView(const RenderRequest& request, const Bounds& bounds) {
    View view = clampView(request.view, bounds, request.width, request.height);
    view = applyDrag(view, request.change.rotateDx, request.change.rotateDy);
    view = applyPan(view, request.change.panDx, request.change.panDy, request.height);
    view = applyZoom(view, request.change.zoom, distanceRange(bounds));
    return clampView(view, bounds, request.width, request.height);
}

FrameSpec frameSpecFor(const RenderRequest& request, const View& view, const Bounds& bounds) {
    FrameSpec frame;
    frame.width = request.width;
    frame.height = request.height;
    frame.camera = cameraMatrices(view, bounds, static_cast<double>(request.width) / request.height);
    frame.light = request.light;
    frame.material = request.material;
    frame.texture = request.texture;
    frame.shading = request.shading;
    frame.filter = request.filter;
    frame.antialiasing = request.antialiasing;
    frame.msaaSamples = request.msaa;
    frame.background = request.background;
    return frame;
}

}  // namespace glserve
