// A texture's mipmap levels in float, built once on the CPU: GL uploads them, the reference samples them.
#pragma once

#include <vector>

#include "image.h"

namespace glserve {

struct TextureLevel {
    int width = 0, height = 0;
    std::vector<float> rgba;  // width * height * 4, in [0, 1], row 0 at t = 0
    const float* at(int x, int y) const { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
};

// Level 0 is `image` / 255; each further level averages 2x2 texels (a box
// filter, as glGenerateMipmap), down to 1x1. In float, so that GL samples
// exactly these values: llvmpipe filters 8-bit textures with 8-bit weights,
// up to 2.4/255 off; float textures cost no measurable time (1.27 vs 1.28 ms
// a 512x512 frame).
std::vector<TextureLevel> buildMipChain(const Image& image);

}  // namespace glserve
