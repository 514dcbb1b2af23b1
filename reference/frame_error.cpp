#include "frame_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace glserve {
namespace {

struct Accumulator {
    std::size_t pixels = 0, over1 = 0, over2 = 0;
    double maxAbs = 0.0, sumSquares = 0.0;

    void add(const std::uint8_t* rgb, const glm::dvec3& reference) {
        double worst = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double e = std::abs(rgb[c] / 255.0 - reference[c]);
            worst = std::max(worst, e);
            sumSquares += e * e;
        }
        maxAbs = std::max(maxAbs, worst);
        over1 += worst > 1.0 / 255 + 1e-9;
        over2 += worst > 2.0 / 255 + 1e-9;
        ++pixels;
    }

    ErrorStats stats() const {
        ErrorStats s;
        s.pixels = pixels;
        if (!pixels) return s;
        s.maxAbs = maxAbs;
        s.rmse = std::sqrt(sumSquares / (3.0 * pixels));
        s.psnrDb = s.rmse > 0 ? 20.0 * std::log10(1.0 / s.rmse) : std::numeric_limits<double>::infinity();
        s.over1 = double(over1) / pixels;
        s.over2 = double(over2) / pixels;
        return s;
    }
};

// Interior: every pixel in the 3x3 neighbourhood is fully covered by one face
// (a crease between two faces is an edge too: which face a pixel on it shows
// depends on the rasterizer's snapping).
std::vector<bool> interiorMask(const ReferenceFrame& coverage) {
    const int w = coverage.width, h = coverage.height;
    std::vector<bool> mask(static_cast<std::size_t>(w) * h, false);
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            const int face = coverage.face[static_cast<std::size_t>(y) * w + x];
            bool full = face != ReferenceFrame::kMixedFaces;
            for (int dy = -1; dy <= 1 && full; ++dy)
                for (int dx = -1; dx <= 1 && full; ++dx) {
                    const std::size_t i = static_cast<std::size_t>(y + dy) * w + x + dx;
                    full = coverage.coverage[i] >= 1.0 && coverage.face[i] == face;
                }
            mask[static_cast<std::size_t>(y) * w + x] = full;
        }
    return mask;
}

}  // namespace

FrameError compareWithReference(const Image& frame, const ReferenceFrame& reference, const ReferenceFrame& coverage) {
    if (frame.width != reference.width || frame.height != reference.height || coverage.width != frame.width ||
        coverage.height != frame.height)
        throw std::invalid_argument("compareWithReference(): the frames differ in size");
    const std::vector<bool> interior = interiorMask(coverage);
    Accumulator inside, edge;
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * frame.width + x;
            if (interior[i]) {
                inside.add(frame.at(x, y), reference.color[i]);
            } else {
                // Edge: any pixel the model touches that is not interior, or that
                // borders one that it touches.
                bool near = false;
                for (int dy = -1; dy <= 1 && !near; ++dy)
                    for (int dx = -1; dx <= 1 && !near; ++dx) {
                        const int nx = x + dx, ny = y + dy;
                        near = nx >= 0 && ny >= 0 && nx < frame.width && ny < frame.height &&
                               coverage.coverage[static_cast<std::size_t>(ny) * frame.width + nx] > 0.0;
                    }
                if (near) edge.add(frame.at(x, y), reference.color[i]);
            }
        }
    return {inside.stats(), edge.stats()};
}

std::string describe(const ErrorStats& s) {
    char text[200];
    std::snprintf(text, sizeof text, "%zu px, max %.2f/255, rmse %.3f/255, PSNR %.1f dB, >1/255 %.2f%%, >2/255 %.2f%%",
                  s.pixels, s.maxAbs * 255, s.rmse * 255, s.psnrDb, s.over1 * 100, s.over2 * 100);
    return text;
}

}  // namespace glserve
