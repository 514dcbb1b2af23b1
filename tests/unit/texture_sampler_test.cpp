// The reference's texture sampler against the OpenGL ES 3.0 spec's formulas (section 3.8.10/3.8.11),
// with expected values worked out by hand on a tiny texture:
//   u = s * w, v = t * h;  NEAREST: i = wrap(floor(u)), j = wrap(floor(v));
//   LINEAR: i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2) (same for j, beta),
//           tau = (1-a)(1-b) t(i0,j0) + a(1-b) t(i1,j0) + (1-a) b t(i0,j1) + a b t(i1,j1);
//   REPEAT: wrap(i) = i mod size, always in [0, size).
//   LINEAR_MIPMAP_LINEAR: lambda <= 0 magnifies (LINEAR on the base level); else levels
//           d1 = floor(lambda), d2 = d1 + 1 (both clamped to the last level), mixed by frac(lambda).
#include <gtest/gtest.h>

#include <vector>

#include "reference/texture_sampler.h"

namespace glserve {
namespace {

// A 4x2 level whose red channel spells its own texel index: red(i, j) = (10 j + i) / 100, so
// t(2, 1) = 0.12, t(3, 0) = 0.03. Green is 1 - red, blue a constant 0.5 (to see channels kept apart).
TextureLevel codedLevel() {
    TextureLevel level{4, 2, {}};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) {
            const float red = static_cast<float>(10 * j + i) / 100.0f;
            level.rgba.insert(level.rgba.end(), {red, 1.0f - red, 0.5f, 1.0f});
        }
    return level;
}

// Float storage: 0.12f is 0.12 to within 1e-8.
constexpr double kFloatTol = 1e-7;

// The sampler keeps a reference to its levels: both live for the whole run.
const TextureSampler& codedSampler() {
    static const std::vector<TextureLevel> levels{codedLevel()};
    static const TextureSampler sampler(levels);
    return sampler;
}

double red(double s, double t, TextureFilter f) { return codedSampler().sample({s, t}, 0.0, f).r; }

TEST(TextureSampler, NearestAtTexelCentersReturnsThatTexel) {
    // s = (i + 0.5)/4, t = (j + 0.5)/2: s = 0.625 -> u = 2.5 -> i = 2; t = 0.75 -> v = 1.5 -> j = 1: t(2,1) = 0.12.
    EXPECT_NEAR(red(0.625, 0.75, TextureFilter::Nearest), 0.12, kFloatTol);
    // s = 0.125 -> u = 0.5 -> i = 0; t = 0.25 -> v = 0.5 -> j = 0: 0.00.
    EXPECT_NEAR(red(0.125, 0.25, TextureFilter::Nearest), 0.00, kFloatTol);
    const glm::dvec3 c = codedSampler().sample({0.875, 0.25}, 0.0, TextureFilter::Nearest);  // t(3, 0) = 0.03
    EXPECT_NEAR(c.r, 0.03, kFloatTol);
    EXPECT_NEAR(c.g, 0.97, kFloatTol);
    EXPECT_NEAR(c.b, 0.5, kFloatTol);
}

TEST(TextureSampler, NearestOnATexelBoundaryTakesTheUpperTexel) {
    // s = 0.5 -> u = 2.0 exactly -> floor = 2 (not 1); t = 0.5 -> v = 1.0 -> j = 1: t(2,1) = 0.12.
    EXPECT_NEAR(red(0.5, 0.5, TextureFilter::Nearest), 0.12, kFloatTol);
    // Just below: s = 0.4999 -> u = 1.9996 -> i = 1; t = 0.4999 -> j = 0: t(1,0) = 0.01.
    EXPECT_NEAR(red(0.4999, 0.4999, TextureFilter::Nearest), 0.01, kFloatTol);
}

TEST(TextureSampler, NearestRepeatsOutsideZeroToOne) {
    // s = 1.25 -> u = 5 -> i = 5 mod 4 = 1; t = -0.25 -> v = -0.5 -> floor = -1 -> -1 mod 2 = 1: t(1,1) = 0.11.
    EXPECT_NEAR(red(1.25, -0.25, TextureFilter::Nearest), 0.11, kFloatTol);
    // s = -3.875 -> u = -15.5 -> floor -16 -> -16 mod 4 = 0; t = 7.25 -> v = 14.5 -> 14 mod 2 = 0: 0.00.
    EXPECT_NEAR(red(-3.875, 7.25, TextureFilter::Nearest), 0.00, kFloatTol);
}

TEST(TextureSampler, NearestJustBelowZeroWrapsToTheLastTexel) {
    // s = -1e-17: u = s * 4 = -4e-17, floor = -1, wrap(-1) = 3 (the spec, and what GL computes from a float s).
    // t = -1e-17: v = -2e-17 -> j = wrap(-1) = 1. Texel (3, 1) = 0.13, not (0, 0) = 0.00.
    // (Reducing s to its fraction first, s - floor(s) = -1e-17 + 1, rounds to exactly 1.0 in double, and
    // 1.0 * 4 = 4 wraps to 0: the reference sampled the opposite edge of the texture.)
    EXPECT_NEAR(red(-1e-17, -1e-17, TextureFilter::Nearest), 0.13, kFloatTol);
    EXPECT_NEAR(red(-1e-17, 0.75, TextureFilter::Nearest), 0.13, kFloatTol);  // (3, 1)
    EXPECT_NEAR(red(0.125, -1e-17, TextureFilter::Nearest), 0.10, kFloatTol);  // (0, 1)
    // Bilinear there: u - 1/2 = -0.5 - 4e-17 -> i0 = -1 -> 3, i1 = 0, alpha = 0.5 (to 1e-16); t = 0.25: j0 = 0,
    // beta = 0: (t(3,0) + t(0,0)) / 2 = 0.015, the same as at s = 0.
    EXPECT_NEAR(red(-1e-17, 0.25, TextureFilter::Bilinear), 0.015, kFloatTol);
}

TEST(TextureSampler, BilinearAtTexelCentersIsExactlyThatTexel) {
    // s = 0.625: u - 1/2 = 2.5 - 0.5 = 2.0 -> i0 = 2, alpha = 0; t = 0.75: v - 1/2 = 1.0 -> j0 = 1, beta = 0.
    EXPECT_NEAR(red(0.625, 0.75, TextureFilter::Bilinear), 0.12, kFloatTol);
    EXPECT_NEAR(red(0.375, 0.25, TextureFilter::Bilinear), 0.01, kFloatTol);  // u-1/2 = 1, v-1/2 = 0
}

TEST(TextureSampler, BilinearBetweenFourTexelsAveragesThem) {
    // s = 0.5: u - 1/2 = 1.5 -> i0 = 1, i1 = 2, alpha = 0.5; t = 0.5: v - 1/2 = 0.5 -> j0 = 0, j1 = 1, beta = 0.5.
    // (t(1,0) + t(2,0) + t(1,1) + t(2,1)) / 4 = (0.01 + 0.02 + 0.11 + 0.12) / 4 = 0.26 / 4 = 0.065.
    EXPECT_NEAR(red(0.5, 0.5, TextureFilter::Bilinear), 0.065, kFloatTol);
}

TEST(TextureSampler, BilinearAtTheEdgeWrapsToTheOppositeSide) {
    // s = 0: u - 1/2 = -0.5 -> i0 = floor(-0.5) = -1 -> wrap 3, i1 = 0, alpha = frac(-0.5) = 0.5;
    // t = 0.25: v - 1/2 = 0 -> j0 = 0, beta = 0.   (t(3,0) + t(0,0)) / 2 = (0.03 + 0) / 2 = 0.015.
    EXPECT_NEAR(red(0.0, 0.25, TextureFilter::Bilinear), 0.015, kFloatTol);
    // s = 0.9375: u - 1/2 = 3.75 - 0.5 = 3.25 -> i0 = 3, i1 = wrap(4) = 0, alpha = 0.25; t = 0.75: j0 = 1, beta = 0.
    // 0.75 * t(3,1) + 0.25 * t(0,1) = 0.75 * 0.13 + 0.25 * 0.10 = 0.0975 + 0.025 = 0.1225.
    EXPECT_NEAR(red(0.9375, 0.75, TextureFilter::Bilinear), 0.1225, kFloatTol);
    // s = 1.0 is s = 0 under REPEAT: the same 0.015 at t = 0.25.
    EXPECT_NEAR(red(1.0, 0.25, TextureFilter::Bilinear), 0.015, kFloatTol);
}

TEST(TextureSampler, BilinearWeightsAreAsymmetricOffCenter) {
    // s = 0.1: u - 1/2 = 0.4 - 0.5 = -0.1 -> i0 = -1 -> 3, i1 = 0, alpha = frac(-0.1) = 0.9.
    // t = 0.3: v - 1/2 = 0.6 - 0.5 = 0.1 -> j0 = 0, j1 = 1, beta = 0.1.
    //   (1-a)(1-b) t(3,0) = 0.1*0.9*0.03 = 0.0027
    //   a(1-b)     t(0,0) = 0.9*0.9*0.00 = 0
    //   (1-a) b    t(3,1) = 0.1*0.1*0.13 = 0.0013
    //   a b        t(0,1) = 0.9*0.1*0.10 = 0.0090      sum = 0.0130
    EXPECT_NEAR(red(0.1, 0.3, TextureFilter::Bilinear), 0.013, kFloatTol);
}

TEST(TextureSampler, TrilinearMixesTheTwoNearestLevelsByTheFractionOfLambda) {
    // Level 0: 2x2 all 0.2; level 1: 1x1 of 1.0. Every bilinear sample of a constant level is that constant.
    std::vector<TextureLevel> levels{{2, 2, std::vector<float>(16, 0.2f)}, {1, 1, {1.0f, 1.0f, 1.0f, 1.0f}}};
    const TextureSampler sampler(levels);
    // lambda = 0.25: d1 = 0, d2 = 1, (1 - 0.25) * 0.2 + 0.25 * 1.0 = 0.15 + 0.25 = 0.4.
    EXPECT_NEAR(sampler.sample({0.3, 0.7}, 0.25, TextureFilter::Trilinear).r, 0.4, kFloatTol);
    // lambda = 5 is past the last level (q = 1): clamped, 1.0.
    EXPECT_NEAR(sampler.sample({0.3, 0.7}, 5.0, TextureFilter::Trilinear).r, 1.0, kFloatTol);
    // lambda = -1 magnifies: LINEAR on level 0: 0.2.
    EXPECT_NEAR(sampler.sample({0.3, 0.7}, -1.0, TextureFilter::Trilinear).r, 0.2, kFloatTol);
    // Bilinear ignores lambda: level 0 even at lambda = 5.
    EXPECT_NEAR(sampler.sample({0.3, 0.7}, 5.0, TextureFilter::Bilinear).r, 0.2, kFloatTol);
}

}  // namespace
}  // namespace glserve
