// The difference between two 8-bit frames of one size (a level of detail against full detail): RMSE, max, PSNR.
#pragma once

#include "model/image.h"

namespace glserve {

struct ImageDiff {
    double rmse = 0.0;     // over R, G, B of every pixel, in [0, 1]
    double maxAbs = 0.0;   // largest channel difference, in [0, 1]
    double psnrDb = 0.0;   // 20 log10(1 / rmse); infinite when the frames are equal
    double over2 = 0.0;    // share of pixels with a channel off by more than 2/255
};

// Both frames must have the same size and 3 or 4 channels (alpha is ignored).
ImageDiff diffImages(const Image& a, const Image& b);

}  // namespace glserve
