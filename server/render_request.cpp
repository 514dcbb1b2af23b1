#include "render_request.h"

#include <cmath>

namespace glserve {

View resultingView(const RenderRequest& request, const Bounds& bounds, bool isHouse) {
    View start = request.view;
    if (!isHouse && !request.distanceGiven) start.distance = framingDistance(bounds, start.fovDegrees);
    View view = clampView(start, bounds, request.width, request.height);
    view = applyDrag(view, request.change.rotateDx, request.change.rotateDy);
    view = applyPan(view, request.change.panDx, request.change.panDy, request.height);
    view = applyZoom(view, request.change.zoom, distanceRange(bounds));
    return clampView(view, bounds, request.width, request.height);
}

FrameSpec frameSpecFor(const RenderRequest& request, const View& view, const Bounds& bounds, int model) {
    FrameSpec frame;
    frame.width = request.width;
    frame.height = request.height;
    frame.camera = cameraMatrices(view, bounds, static_cast<double>(request.width) / request.height);
    frame.light = request.light;
    frame.material = request.material;
    frame.texture = request.textureFromModel ? TextureName::Brick : request.texture;  // the house's own is brick
    frame.model = model;
    frame.modelTextures = model >= 0 && (request.textureFromModel || !request.textureGiven);
    frame.overrideMaterial = request.materialGiven;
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
