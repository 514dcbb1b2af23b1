// The reference's Phong model against values worked out by hand from the formula of docs/architecture.md:
// color = Ia*Ka + Id*Kd*max(N.L, 0) + Is*Ks*max(R.V, 0)^n, the specular term only where N.L > 0,
// L = normalize(light - p), V = normalize(-p), R = reflect(-L, N) = -L - 2 (N.-L) N. Unclamped here.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/phong_model.h"

namespace glserve {
namespace {

constexpr double kTight = 1e-12;
const double kHalfSqrt2 = std::sqrt(0.5);  // 0.70710678...

Light defaultLight() { return Light{}; }  // position (0, 0, 2), Ia 0.2, Id 0.8, Is 1

void expectColor(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance = kTight) {
    EXPECT_NEAR(actual.r, expected.r, tolerance);
    EXPECT_NEAR(actual.g, expected.g, tolerance);
    EXPECT_NEAR(actual.b, expected.b, tolerance);
}

TEST(PhongModel, HeadOnLightSumsAllThreeTermsUnclamped) {
    // p = (0, 0, -1), N = (0, 0, 1), light (0, 0, 2): L = (0, 0, 3)/3 = (0, 0, 1), N.L = 1.
    // V = (0, 0, 1)/1. R = -L - 2 (N.-L) N = (0, 0, -1) + 2 (0, 0, 1) = (0, 0, 1); R.V = 1, 1^32 = 1.
    // color = 0.2*1 + 0.8*1*1 + 1*1*1 = 2.0 per channel (the clamp is the renderer's job).
    expectColor(phongLighting(defaultLight(), Material{}, {0, 0, -1}, {0, 0, 1}), glm::dvec3(2.0));
}

TEST(PhongModel, FortyFiveDegreeLightMultipliesPerChannel) {
    // p = (0, 0, -2), N = (0, 0, 1), light (2, 0, 0): light - p = (2, 0, 2), L = (a, 0, a), a = 1/sqrt 2.
    // N.L = a = 0.70711. V = (0, 0, 1). R = (-a, 0, -a) - 2 (-a) (0, 0, 1) = (-a, 0, a); R.V = a.
    // n = 2: a^2 = 0.5 exactly.
    // Ka (1, 0.5, 0), Kd (0.5, 1, 0), Ks (0, 0, 1), with Ia 0.2, Id 0.8, Is 1:
    //   r = 0.2*1   + 0.8*0.5*a + 0      = 0.2 + 0.282843 = 0.482843
    //   g = 0.2*0.5 + 0.8*1*a   + 0      = 0.1 + 0.565685 = 0.665685
    //   b = 0       + 0         + 1*0.5  = 0.5
    Light light = defaultLight();
    light.position = {2, 0, 0};
    Material m;
    m.ambient = {1, 0.5, 0};
    m.diffuse = {0.5, 1, 0};
    m.specular = {0, 0, 1};
    m.shininess = 2;
    expectColor(phongLighting(light, m, {0, 0, -2}, {0, 0, 1}), {0.2 + 0.4 * kHalfSqrt2, 0.1 + 0.8 * kHalfSqrt2, 0.5});
    expectColor(phongLighting(light, m, {0, 0, -2}, {0, 0, 1}), {0.482843, 0.665685, 0.5}, 1e-6);
}

TEST(PhongModel, ShininessThirtyTwoOfCosFortyFiveIsTwoToMinusSixteen) {
    // Same geometry: R.V = a = 2^-1/2, so a^32 = 2^-16 = 1/65536 = 1.52588e-5.
    // Default material: color = 0.2 + 0.8 a + 2^-16 = 0.2 + 0.565685 + 0.0000153 = 0.765701.
    Light light = defaultLight();
    light.position = {2, 0, 0};
    const glm::dvec3 c = phongLighting(light, Material{}, {0, 0, -2}, {0, 0, 1});
    expectColor(c, glm::dvec3(0.2 + 0.8 * kHalfSqrt2 + 1.0 / 65536), 1e-12);
}

TEST(PhongModel, ShininessZeroGivesFullSpecularWhereTheFaceIsLit) {
    // N = (1, 0, 0) at p = (0, 0, -2), light (2, 0, 0): L = (a, 0, a), N.L = a > 0 (lit),
    // R = (-a, 0, -a) - 2 (-a) (1, 0, 0) = (a, 0, -a); V = (0, 0, 1); R.V = -a < 0.
    // n = 32: max(-a, 0)^32 = 0   -> 0.2 + 0.8 a     = 0.765685.
    // n = 0:  x^0 = 1 (DESIGN: shininess 0 is legal, weight 1 where N.L > 0) -> 0.2 + 0.8 a + 1 = 1.765685.
    Light light = defaultLight();
    light.position = {2, 0, 0};
    Material m;
    expectColor(phongLighting(light, m, {0, 0, -2}, {1, 0, 0}), glm::dvec3(0.2 + 0.8 * kHalfSqrt2));
    m.shininess = 0;
    expectColor(phongLighting(light, m, {0, 0, -2}, {1, 0, 0}), glm::dvec3(1.2 + 0.8 * kHalfSqrt2));
    EXPECT_EQ(specularWeight(0.0, 0.0), 1.0);   // pow(0, 0) is undefined in GLSL: the guard says 1
    EXPECT_EQ(specularWeight(-0.5, 0.0), 1.0);
    EXPECT_EQ(specularWeight(-0.5, 32.0), 0.0);
    EXPECT_EQ(specularWeight(0.5, 3.0), 0.125);  // 0.5^3
}

TEST(PhongModel, LightBehindTheFaceGivesAmbientOnlyEvenAtShininessZero) {
    // p = (0, 0, -2), N = (0, 0, 1), light (0, 0, -5): L = (0, 0, -3)/3 = (0, 0, -1), N.L = -1 <= 0.
    // The gate drops diffuse and specular: 0.2 per channel, also with n = 0 (where x^0 = 1 would leak 1.0).
    Light light = defaultLight();
    light.position = {0, 0, -5};
    Material m;
    m.shininess = 0;
    expectColor(phongLighting(light, m, {0, 0, -2}, {0, 0, 1}), glm::dvec3(0.2));
}

TEST(PhongModel, GrazingLightWithNDotLExactlyZeroIsNotLit) {
    // light (3, 0, -2), p = (0, 0, -2): L = (1, 0, 0), N = (0, 0, 1): N.L = 0 exactly; the gate is N.L > 0.
    Light light = defaultLight();
    light.position = {3, 0, -2};
    Material m;
    m.shininess = 0;
    expectColor(phongLighting(light, m, {0, 0, -2}, {0, 0, 1}), glm::dvec3(0.2));
}

TEST(PhongModel, LightOnTheSurfaceCountsAsHeadOn) {
    // light == p: light - p = 0 has no direction; DESIGN: "no normalize of a zero vector", the fallback is N.
    // L = N = (0, 0, 1), N.L = 1, R = N, V = (0, 0, 1), R.V = 1: 0.2 + 0.8 + 1 = 2.0.
    Light light = defaultLight();
    light.position = {0, 0, -2};
    expectColor(phongLighting(light, Material{}, {0, 0, -2}, {0, 0, 1}), glm::dvec3(2.0));
}

TEST(PhongModel, SafeNormalizeSurvivesHugeAndZeroVectors) {
    // (3e300, 4e300, 0): dot(v, v) would overflow to inf; scaled by the largest component it is (0.6, 0.8, 0).
    expectColor(safeNormalize({3e300, 4e300, 0}, {0, 0, 1}), {0.6, 0.8, 0.0});
    expectColor(safeNormalize({0, 0, 0}, {0, 1, 0}), {0, 1, 0});
    expectColor(safeNormalize({INFINITY, 0, 0}, {0, 1, 0}), {0, 1, 0});
    expectColor(safeNormalize({NAN, 0, 0}, {0, 1, 0}), {0, 1, 0});
}

}  // namespace
}  // namespace glserve
