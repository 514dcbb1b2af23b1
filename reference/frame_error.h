// Error of a rendered 8-bit frame against the double-precision reference, interior and edges apart.
#pragma once

#include <cstddef>
#include <string>

#include "model/image.h"
#include "reference_renderer.h"

namespace glserve {

struct ErrorStats {
    std::size_t pixels = 0;
    double maxAbs = 0.0;     // over pixels and R, G, B, in [0, 1]
    double rmse = 0.0;
    double psnrDb = 0.0;     // 20 log10(1 / rmse); infinite when rmse is 0
    double over1 = 0.0;      // share of pixels with a channel off by more than 1/255
    double over2 = 0.0;      // ... by more than 2/255
};

struct FrameError {
    ErrorStats interior;  // fully covered in `coverage`, eroded by one pixel
    ErrorStats edge;      // partly covered, or next to the model's silhouette
};

// `reference` gives the colors to compare with; `coverage` (usually the
// supersampled reference of the same frame) says which pixels are interior.
FrameError compareWithReference(const Image& frame, const ReferenceFrame& reference, const ReferenceFrame& coverage);

std::string describe(const ErrorStats& stats);

}  // namespace glserve
