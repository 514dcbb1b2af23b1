#include "mip_chain.h"

#include <algorithm>

namespace glserve {
namespace {

TextureLevel halve(const TextureLevel& src) {
    TextureLevel dst{std::max(src.width / 2, 1), std::max(src.height / 2, 1), {}};
    dst.rgba.resize(static_cast<std::size_t>(dst.width) * dst.height * 4);
    for (int y = 0; y < dst.height; ++y)
        for (int x = 0; x < dst.width; ++x) {
            const int x0 = std::min(2 * x, src.width - 1), x1 = std::min(2 * x + 1, src.width - 1);
            const int y0 = std::min(2 * y, src.height - 1), y1 = std::min(2 * y + 1, src.height - 1);
            float* out = dst.rgba.data() + (static_cast<std::size_t>(y) * dst.width + x) * 4;
            for (int c = 0; c < 4; ++c)
                out[c] = 0.25f * (src.at(x0, y0)[c] + src.at(x1, y0)[c] + src.at(x0, y1)[c] + src.at(x1, y1)[c]);
        }
    return dst;
}

}  // namespace

std::vector<TextureLevel> buildMipChain(const Image& image) {
    TextureLevel base{image.width, image.height, {}};
    base.rgba.resize(static_cast<std::size_t>(image.width) * image.height * 4);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 4; ++c)
                base.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4 + c] =
                    c < image.channels ? image.at(x, y)[c] / 255.0f : 1.0f;
    std::vector<TextureLevel> levels{std::move(base)};
    while (levels.back().width > 1 || levels.back().height > 1) levels.push_back(halve(levels.back()));
    return levels;
}

}  // namespace glserve
