#include "texture_gen.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace glserve {
namespace {

constexpr int kSize = 256;

// Integer hash -> [0, 1): the same texture on every machine, no RNG state.
double hash01(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
    std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return (h & 0xffffffu) / 16777216.0;
}

// Value noise on a lattice of `period` cells, so the texture tiles.
double periodicNoise(double u, double v, int period, std::uint32_t seed) {
    const double x = u * period, y = v * period;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    auto lattice = [&](int i, int j) {
        return hash01(static_cast<std::uint32_t>(((i % period) + period) % period),
                      static_cast<std::uint32_t>(((j % period) + period) % period), seed);
    };
    const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
    const double a = lattice(x0, y0) + (lattice(x0 + 1, y0) - lattice(x0, y0)) * sx;
    const double b = lattice(x0, y0 + 1) + (lattice(x0 + 1, y0 + 1) - lattice(x0, y0 + 1)) * sx;
    return a + (b - a) * sy;
}

void put(Image& image, int x, int y, double r, double g, double b) {
    std::uint8_t* p = image.at(x, y);
    auto byte = [](double c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); };
    p[0] = byte(r);
    p[1] = byte(g);
    p[2] = byte(b);
    p[3] = 255;
}

// Running bond: 8 courses of 4 bricks, every other course shifted half a brick.
Image makeBrick() {
    Image image(kSize, kSize);
    constexpr int courseHeight = kSize / 8, brickWidth = kSize / 4, mortar = 3;
    for (int y = 0; y < kSize; ++y) {
        const int course = y / courseHeight;
        for (int x = 0; x < kSize; ++x) {
            const int shifted = (x + (course % 2) * brickWidth / 2) % kSize;
            const int brick = shifted / brickWidth;
            const bool isMortar = y % courseHeight < mortar || shifted % brickWidth < mortar;
            const double u = static_cast<double>(x) / kSize, v = static_cast<double>(y) / kSize;
            const double grain = periodicNoise(u, v, 64, 7) * 0.5 + periodicNoise(u, v, 16, 11) * 0.5;
            if (isMortar) {
                const double m = 0.72 + 0.08 * grain;
                put(image, x, y, m, m * 0.98, m * 0.93);
                continue;
            }
            const double tone = 0.85 + 0.3 * hash01(static_cast<std::uint32_t>(brick), static_cast<std::uint32_t>(course), 3);
            const double shade = tone * (0.88 + 0.24 * grain);
            put(image, x, y, 0.66 * shade, 0.27 * shade, 0.18 * shade);
        }
    }
    return image;
}

// Eight horizontal planks with wavy grain and dark seams between them.
Image makeWood() {
    Image image(kSize, kSize);
    constexpr int plankHeight = kSize / 8;
    for (int y = 0; y < kSize; ++y) {
        const int plank = y / plankHeight;
        const double within = static_cast<double>(y % plankHeight) / plankHeight;
        for (int x = 0; x < kSize; ++x) {
            const double u = static_cast<double>(x) / kSize, v = static_cast<double>(y) / kSize;
            const double warp = periodicNoise(u, v, 8, 19 + static_cast<std::uint32_t>(plank)) * 2.5;
            const double ring = 0.5 + 0.5 * std::sin(2.0 * 3.14159265358979 * (within * 3.0 + warp));
            const double fine = periodicNoise(u, v, 128, 23);
            const double tone = 0.9 + 0.2 * hash01(static_cast<std::uint32_t>(plank), 0, 29);
            double shade = tone * (0.75 + 0.2 * ring + 0.08 * fine);
            if (y % plankHeight < 2) shade *= 0.45;  // the seam
            put(image, x, y, 0.80 * shade, 0.55 * shade, 0.30 * shade);
        }
    }
    return image;
}

}  // namespace

const std::vector<TextureLevel>& builtinTextureLevels(TextureName name) {
    static const std::vector<TextureLevel> brick = buildMipChain(makeTexture(TextureName::Brick));
    static const std::vector<TextureLevel> wood = buildMipChain(makeTexture(TextureName::Wood));
    static const std::vector<TextureLevel> white = buildMipChain(makeTexture(TextureName::None));
    switch (name) {
        case TextureName::Brick: return brick;
        case TextureName::Wood: return wood;
        case TextureName::None: break;
    }
    return white;
}

Image makeTexture(TextureName name) {
    switch (name) {
        case TextureName::Brick: return makeBrick();
        case TextureName::Wood: return makeWood();
        case TextureName::None: break;
    }
    Image white(1, 1);
    put(white, 0, 0, 1.0, 1.0, 1.0);
    return white;
}

}  // namespace glserve
