// The fixed set of views every accuracy figure is measured over (tests and bench share it).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/frame_spec.h"
#include "model/model.h"

namespace glserve {

// At least 20 named views: front, turns, from above and below, close and far, panned.
std::vector<std::pair<std::string, View>> accuracyViews();

// The frame the accuracy figures use for `view`: the built-in house (model 0), default light, its own material and brick.
FrameSpec accuracyFrame(const View& view, int width, int height);

// At least 10 named views of a model with these bounds, as a request makes
// them: framed by the bounding sphere (framingDistance) unless closer or
// farther on purpose, clamped as the server clamps; turns, above, below,
// close, far, panned, wide. Odd ones are marked to override the model's
// materials with the default (specular) one, so a highlight is measured too.
struct ModelView {
    std::string name;
    View view;
    bool overrideMaterial = false;
};
std::vector<ModelView> modelAccuracyViews(const Bounds& bounds, int width, int height);

// The frame a request for a model at `view` gets (server/render_request.cpp's
// frameSpecFor with the defaults): default light, the model's own materials
// and textures; model index 0, as for a renderer given just this model.
FrameSpec modelAccuracyFrame(const Model& model, const ModelView& view, int width, int height);

}  // namespace glserve
