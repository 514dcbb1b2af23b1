// The fixed set of views every accuracy figure is measured over (tests and bench share it).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/frame_spec.h"
#include "model/mesh.h"

namespace glserve {

// At least 20 named views: front, turns, from above and below, close and far, panned.
std::vector<std::pair<std::string, View>> accuracyViews();

// The frame the accuracy figures use for `view`: the built-in house, default light and material.
FrameSpec accuracyFrame(const View& view, int width, int height);

}  // namespace glserve
