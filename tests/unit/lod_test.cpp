// The LOD chain built at load (model/lod.h) and the per-frame choice of a level, without GL.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "model/bounding_sphere.h"
#include "model/lod.h"
#include "model/model.h"
#include "testing/shape_gen.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";

void expectChainIsSound(const Primitive& p, const LodOptions& options) {
    std::size_t previous = p.indices.size();
    double previousError = 0.0;
    for (std::size_t k = 0; k < p.lods.size(); ++k) {
        const LodLevel& lod = p.lods[k];
        SCOPED_TRACE("level " + std::to_string(k + 1));
        ASSERT_EQ(lod.indices.size() % 3, 0u);
        EXPECT_LT(lod.indices.size(), previous - previous / 10) << "each level takes at least a tenth off the one before";
        EXPECT_GE(lod.indices.size() / 3, options.minTriangles / 2);
        EXPECT_GE(lod.error, previousError) << "errors must not decrease along the chain";
        EXPECT_TRUE(std::isfinite(lod.error));
        for (std::uint32_t i : lod.indices) ASSERT_LT(i, p.positions.size());
        previous = lod.indices.size();
        previousError = lod.error;
    }
}

TEST(LodChain, SphereHalvesDownToAFewHundredWithGrowingErrors) {
    Model m = sphereModel(6);  // 81,920 triangles
    const LodOptions options;
    const LodBuildStats stats = buildLodChains(m, options);
    const Primitive& p = m.primitives[0];
    ASSERT_GE(p.lods.size(), 6u) << "82k triangles halve at least 6 times before 300";
    expectChainIsSound(p, options);
    EXPECT_LT(p.lods.back().indices.size() / 3, 2 * options.minTriangles + 200);
    EXPECT_GT(p.lods.back().error, 0.0);
    // A unit sphere's chords: an error in model units, not relative (a few hundredths at ~600 triangles).
    EXPECT_LT(p.lods.back().error, 0.2);
    EXPECT_EQ(stats.levels, p.lods.size());
    EXPECT_EQ(stats.primitivesWithLevels, 1u);
    EXPECT_FALSE(stats.budgetExhausted);
}

TEST(LodChain, CadPartsGetLevelsOfSmallErrorToo) {
    // Levels by error, not by halving: the engine's parts lose their first half only at a large
    // error (thin features; a halving chain's first level was 30 units off on a 418-unit model),
    // yet a fifth to a tenth of them goes at a small one, and the chain reaches the floor.
    const std::string engine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    if (!std::filesystem::exists(engine)) GTEST_SKIP() << engine << " missing (assimp-testmodels)";
    ModelLoadOptions options;
    options.lod.normalMaps = false;  // the chains alone
    const Model m = loadModel(engine, options);
    std::size_t withLevels = 0;
    for (const Primitive& p : m.primitives) {
        expectChainIsSound(p, options.lod);
        if (p.lods.empty()) continue;
        ++withLevels;
        EXPECT_LT(p.lods.front().error, 0.005 * m.bounds.radius()) << p.indices.size() / 3 << " triangles";
        EXPECT_LT(p.lods.front().indices.size(), p.indices.size());
    }
    EXPECT_GE(withLevels, 25u) << "of 34 materials' primitives";
}

// The distance from the origin to triangle (a, b, c): to its plane where the
// foot lies inside it, else to its nearest edge. Written here, apart from
// model/surface_bvh.h, which the chain's errors are measured with.
double originDistance(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const glm::dvec3 foot = glm::dot(n, a) * n;
    const auto inside = [&](const glm::dvec3& u, const glm::dvec3& v) { return glm::dot(glm::cross(v - u, foot - u), n) >= 0.0; };
    if (inside(a, b) && inside(b, c) && inside(c, a)) return std::abs(glm::dot(n, a));
    const auto segment = [](const glm::dvec3& u, const glm::dvec3& v) {
        const double t = std::clamp(-glm::dot(u, v - u) / glm::dot(v - u, v - u), 0.0, 1.0);
        return glm::length(u + t * (v - u));
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

// A level's error is how far its surface may lie from the full one. On a
// unit sphere that is known without the simplifier or a BVH: a triangle with
// its corners on the sphere lies 1 - (its distance from the centre) inside
// it at its deepest point, and the full mesh is itself that far inside at
// most by its own deepest triangle. The chain measures at vertices and
// centroids, not at the deepest point: 0.88 to 1.0 of this bound over the
// levels; meshoptimizer's own measure alone was 0.14 to 0.65 of it.
TEST(LodChain, ALevelsErrorIsAtLeastItsDistanceFromTheFullSurface) {
    Model m = sphereModel(6);
    LodOptions options;
    options.normalMaps = false;  // the chain's errors alone
    buildLodChains(m, options);
    const Primitive& p = m.primitives[0];
    const auto deepest = [&](const std::vector<std::uint32_t>& indices) {
        double out = 0.0;
        for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
            out = std::max(out, 1.0 - originDistance(glm::dvec3(p.positions[indices[t]]), glm::dvec3(p.positions[indices[t + 1]]),
                                                      glm::dvec3(p.positions[indices[t + 2]])));
        return out;
    };
    const double fullDepth = deepest(p.indices);
    ASSERT_GE(p.lods.size(), 4u);
    for (std::size_t k = 0; k < p.lods.size(); ++k) {
        const double depth = deepest(p.lods[k].indices) - fullDepth;
        EXPECT_GE(p.lods[k].error, 0.8 * depth) << "level " << k + 1 << ", " << p.lods[k].indices.size() / 3 << " triangles";
        EXPECT_LT(p.lods[k].error, 3.0 * deepest(p.lods[k].indices)) << "level " << k + 1 << ": not far above it either";
    }
}

TEST(LodChain, ErrorsAreInModelUnits) {
    Model small = sphereModel(5), large = sphereModel(5);
    for (glm::vec3& v : large.primitives[0].positions) v *= 10.0f;
    buildLodChains(small);
    buildLodChains(large);
    ASSERT_EQ(small.primitives[0].lods.size(), large.primitives[0].lods.size());
    for (std::size_t k = 0; k < small.primitives[0].lods.size(); ++k)
        // Not exactly 10x: in float the simplifier meets ties differently at
        // another scale, and the measured distance is of those other collapses.
        EXPECT_NEAR(large.primitives[0].lods[k].error, 10.0 * small.primitives[0].lods[k].error,
                    0.25 * large.primitives[0].lods[k].error);
}

TEST(LodChain, SmallPrimitivesGetNoLevels) {
    Model m = sphereModel(2);  // 320 triangles: below 2 * minTriangles
    buildLodChains(m);
    EXPECT_TRUE(m.primitives[0].lods.empty());
}

TEST(LodChain, IsDeterministicAndEntersTheContentHash) {
    Model a = sphereModel(5), b = sphereModel(5);
    const std::uint64_t before = a.contentHash;
    buildLodChains(a);
    buildLodChains(b);
    EXPECT_NE(a.contentHash, before);
    EXPECT_EQ(a.contentHash, b.contentHash);
    ASSERT_EQ(a.primitives[0].lods.size(), b.primitives[0].lods.size());
    for (std::size_t k = 0; k < a.primitives[0].lods.size(); ++k)
        EXPECT_EQ(a.primitives[0].lods[k].indices, b.primitives[0].lods[k].indices);
    LodOptions fewer;
    fewer.maxLevels = 2;
    Model c = sphereModel(5);
    buildLodChains(c, fewer);
    EXPECT_EQ(c.primitives[0].lods.size(), 2u);
    EXPECT_NE(c.contentHash, a.contentHash);
}

TEST(LodChain, TheBudgetBoundsTheBuild) {
    Model m = sphereModel(5);
    LodOptions none;
    none.budgetMs = 0.0;
    const LodBuildStats stats = buildLodChains(m, none);
    EXPECT_TRUE(stats.budgetExhausted);
    EXPECT_TRUE(m.primitives[0].lods.empty());
}

TEST(LodChain, BunnyAtLoad) {
    if (!std::filesystem::exists(kBunny)) GTEST_SKIP() << kBunny << " missing (glmark2-data)";
    const auto start = std::chrono::steady_clock::now();
    const Model m = loadModel(kBunny);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(m.primitives.size(), 1u);
    const Primitive& p = m.primitives[0];
    EXPECT_EQ(p.indices.size() / 3, 69666u);
    EXPECT_GE(p.lods.size(), 6u);
    expectChainIsSound(p, LodOptions{});
    // A smooth surface keeps its halving chain alone: no levels by error before it.
    for (std::size_t k = 0; k < p.lods.size(); ++k)
        EXPECT_LE(p.lods[k].indices.size() / 3, (p.indices.size() / 3 >> (k + 1)) * 13 / 10 + 3) << "level " << k + 1;
    EXPECT_GT(m.lodBuild.milliseconds, 0.0);
    // The bake of its normal maps aside (measured in bench/lod; under ASan it takes seconds).
    EXPECT_LT(m.lodBuild.milliseconds - m.lodBuild.normalMapMilliseconds, 5000.0)
        << "the chain is a few simplifications of 70k triangles";
    EXPECT_GT(m.lodBuild.normalMaps, 0u);
    EXPECT_LE(m.lodBuild.milliseconds, ms);
    ModelLoadOptions without;
    without.buildLod = false;
    EXPECT_TRUE(loadModel(kBunny, without).primitives[0].lods.empty());
}

TEST(LodChain, PrefilteredNormalsFollowTheMeanSurfaceNotItsNoise) {
    // A sphere whose normals carry deterministic noise: a level's normals should
    // be nearer the true normal (the position) than the noisy samples they replace.
    Model noisy = sphereModel(6);
    Primitive& p = noisy.primitives[0];
    std::uint32_t state = 12345;
    auto noise = [&] {
        state = state * 1664525u + 1013904223u;
        return (float(state >> 8) / float(1u << 24) - 0.5f) * 0.6f;
    };
    for (glm::vec3& n : p.normals) n = glm::normalize(n + glm::vec3(noise(), noise(), noise()));
    Model plain = noisy;
    LodOptions off;
    off.prefilterNormals = false;
    buildLodChains(plain, off);
    buildLodChains(noisy);
    ASSERT_GE(p.lods.size(), 4u);
    EXPECT_TRUE(plain.primitives[0].lods[0].normals.empty());
    for (std::size_t k = 0; k < p.lods.size(); ++k) {
        const LodLevel& lod = p.lods[k];
        ASSERT_EQ(lod.normals.size(), p.positions.size());
        double sampled = 0.0, filtered = 0.0;
        for (std::uint32_t i : lod.indices) {
            EXPECT_NEAR(glm::length(lod.normals[i]), 1.0f, 1e-4f);
            const glm::vec3 truth = glm::normalize(p.positions[i]);
            sampled += 1.0 - glm::dot(p.normals[i], truth);
            filtered += 1.0 - glm::dot(lod.normals[i], truth);
        }
        // Level 1 keeps every other vertex (a mean of about two), coarser ones average more.
        EXPECT_LT(filtered, sampled * (k == 0 ? 0.8 : 0.5)) << "level " << k + 1 << ": the mean of the cell, not one noisy sample";
    }
}

TEST(LodChain, PrefilteringKeepsCreasesSharp) {
    // A cube of 6 separate faces (flat normals, split at the edges): averaging
    // across a 90-degree crease would bend its normals; none may move.
    Model cube;
    Primitive& p = cube.primitives.emplace_back();
    const int n = 24;  // quads per side
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f}) {
            glm::vec3 normal(0.0f);
            normal[axis] = sign;
            const glm::vec3 u = axis == 0 ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
            const glm::vec3 v = glm::cross(normal, u);
            const auto base = static_cast<std::uint32_t>(p.positions.size());
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    p.positions.push_back(normal + u * (2.0f * i / n - 1) + v * (2.0f * j / n - 1));
                    p.normals.push_back(normal);
                }
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const std::uint32_t a = base + std::uint32_t(i * (n + 1) + j), b = a + std::uint32_t(n + 1);
                    p.indices.insert(p.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
                }
        }
    cube.materials.push_back({});
    buildLodChains(cube);
    ASSERT_FALSE(p.lods.empty());
    for (const LodLevel& lod : p.lods)
        for (std::uint32_t i : lod.indices) ASSERT_NEAR(glm::dot(lod.normals[i], p.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
}

TEST(LodSelect, ProjectedErrorFollowsTheFormula) {
    const LodView view{512.0, std::tan(M_PI / 8), 0.1};
    // e * H / (2 tan(fov/2) * (d - r))
    EXPECT_NEAR(projectedErrorPixels(0.01, 5.0, 1.0, view), 0.01 * 512 / (2 * std::tan(M_PI / 8) * 4.0), 1e-12);
    // Inside the sphere, the near plane bounds the depth.
    EXPECT_NEAR(projectedErrorPixels(0.01, 1.0, 2.0, view), 0.01 * 512 / (2 * std::tan(M_PI / 8) * 0.1), 1e-12);
    EXPECT_EQ(projectedErrorPixels(0.0, 5.0, 1.0, view), 0.0);
}

TEST(LodSelect, PicksTheCoarsestLevelWithinTheBound) {
    const LodView view{512.0, std::tan(M_PI / 8), 0.1};
    const std::vector<double> errors = {0.0, 0.001, 0.004, 0.016, 0.064};
    const double at2 = projectedErrorPixels(errors[2], 5.0, 1.0, view);
    EXPECT_EQ(selectLevel(errors, 5.0, 1.0, view, at2), 2u) << "an error exactly at the bound is within it";
    EXPECT_EQ(selectLevel(errors, 5.0, 1.0, view, at2 * 0.999), 1u);
    EXPECT_EQ(selectLevel(errors, 5.0, 1.0, view, 1e9), 4u);
    EXPECT_EQ(selectLevel(errors, 5.0, 1.0, view, 0.0), 0u);
    EXPECT_EQ(selectLevel(std::vector<double>{0.0}, 5.0, 1.0, view, 1e9), 0u) << "no chain: full detail";
    // Farther away, never finer.
    std::size_t last = 0;
    for (double d = 1.5; d < 1000.0; d *= 1.3) {
        const std::size_t level = selectLevel(errors, d, 1.0, view, 1.0);
        EXPECT_GE(level, last) << "at distance " << d;
        last = level;
    }
    EXPECT_EQ(last, 4u);
}

TEST(LodSelect, BoundingSphereHoldsEveryPosition) {
    const Primitive p = subdividedSphere(3);
    const BoundingSphere s = boundingSphere(p.positions);
    for (const glm::vec3& v : p.positions) EXPECT_LE(glm::length(v - s.center), s.radius);
    EXPECT_NEAR(s.radius, 1.0f, 1e-3f);
}

}  // namespace
}  // namespace glserve
