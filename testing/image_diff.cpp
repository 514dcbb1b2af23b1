#include "image_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace glserve {

ImageDiff diffImages(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.channels < 3 || b.channels < 3)
        throw std::invalid_argument("diffImages: frames of different sizes or without RGB");
    ImageDiff d;
    double sum = 0.0;
    int worst = 0;
    std::size_t over = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::uint8_t* p = a.at(x, y);
            const std::uint8_t* q = b.at(x, y);
            int pixelWorst = 0;
            for (int c = 0; c < 3; ++c) {
                const int e = std::abs(int(p[c]) - int(q[c]));
                sum += double(e) * e;
                pixelWorst = std::max(pixelWorst, e);
            }
            worst = std::max(worst, pixelWorst);
            if (pixelWorst > 2) ++over;
        }
    const double pixels = double(a.width) * a.height;
    d.rmse = std::sqrt(sum / (3.0 * pixels)) / 255.0;
    d.maxAbs = worst / 255.0;
    d.psnrDb = d.rmse > 0 ? 20.0 * std::log10(1.0 / d.rmse) : std::numeric_limits<double>::infinity();
    d.over2 = double(over) / pixels;
    return d;
}

}  // namespace glserve
