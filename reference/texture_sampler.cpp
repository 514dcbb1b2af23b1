#include "texture_sampler.h"

#include <algorithm>
#include <cmath>

namespace glserve {
namespace {

int wrap(int i, int size) {  // GL_REPEAT
    const int m = i % size;
    return m < 0 ? m + size : m;
}

}  // namespace

TextureSampler::TextureSampler(const std::vector<TextureLevel>& levels) : levels_(levels) {}

glm::dvec4 TextureSampler::texel(const TextureLevel& level, int i, int j) const {
    const float* p = level.at(wrap(i, level.width), wrap(j, level.height));
    return glm::dvec4(p[0], p[1], p[2], p[3]);
}

glm::dvec4 TextureSampler::nearest(const TextureLevel& level, glm::dvec2 uv) const {
    return texel(level, static_cast<int>(std::floor(uv.x * level.width)), static_cast<int>(std::floor(uv.y * level.height)));
}

glm::dvec4 TextureSampler::bilinear(const TextureLevel& level, glm::dvec2 uv) const {
    const double u = uv.x * level.width - 0.5, v = uv.y * level.height - 0.5;
    const double fu = std::floor(u), fv = std::floor(v);
    const int i = static_cast<int>(fu), j = static_cast<int>(fv);
    const double a = u - fu, b = v - fv;
    return (1 - a) * (1 - b) * texel(level, i, j) + a * (1 - b) * texel(level, i + 1, j) +
           (1 - a) * b * texel(level, i, j + 1) + a * b * texel(level, i + 1, j + 1);
}

glm::dvec3 TextureSampler::sample(glm::dvec2 uv, double lod, TextureFilter filter) const {
    return glm::dvec3(sampleRgba(uv, lod, filter));
}

glm::dvec4 TextureSampler::sampleRgba(glm::dvec2 uv, double lod, TextureFilter filter) const {
    // Far outside [0, 1] the repeat would lose precision; the fraction is what repeats.
    uv -= glm::floor(uv);
    // A tiny negative s (-1e-17) reduces to 1 - 1e-17, which rounds to exactly 1.0; s * w = w would wrap to
    // texel 0, where GL's floor(s * w) = -1 wraps to texel w - 1. The largest double below 1 keeps that.
    uv = glm::min(uv, glm::dvec2(std::nextafter(1.0, 0.0)));
    if (filter == TextureFilter::Nearest) return nearest(levels_.front(), uv);
    if (filter == TextureFilter::Bilinear || !(lod > 0.0)) return bilinear(levels_.front(), uv);
    // GL_LINEAR_MIPMAP_LINEAR: bilinear in the two nearest levels, mixed by the fraction of lambda.
    const double maxLevel = static_cast<double>(levels_.size() - 1);
    const double l = std::min(lod, maxLevel);
    const int lower = static_cast<int>(std::floor(l));
    const int upper = std::min(lower + 1, static_cast<int>(maxLevel));
    const double f = l - lower;
    return (1 - f) * bilinear(levels_[lower], uv) + f * bilinear(levels_[upper], uv);
}

}  // namespace glserve
