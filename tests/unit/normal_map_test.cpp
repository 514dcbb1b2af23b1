// Normal maps of coarse levels (issue 11): the BVH's closest point against a brute-force scan, the bake
// against analytic normals (a sphere's are its positions) and hand-built cases, and which levels get a map.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "model/lod.h"
#include "model/model.h"
#include "model/normal_map.h"
#include "testing/shape_gen.h"
#include "model/surface_bvh.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)));
}

// The triangles of a primitive's level 0 as the BVH takes them, named by index.
SurfaceBvh bvhOf(const Primitive& p) {
    std::vector<SurfaceBvh::Triangle> triangles;
    std::vector<std::uint32_t> ids;
    for (std::uint32_t t = 0; 3 * std::size_t(t) < p.indices.size(); ++t) {
        triangles.push_back({p.positions[p.indices[3 * t]], p.positions[p.indices[3 * t + 1]], p.positions[p.indices[3 * t + 2]]});
        ids.push_back(t);
    }
    return SurfaceBvh::build(triangles, ids);
}

// A texel's normal, bilinear as GL samples it at texture coordinate uv.
glm::dvec3 sample(const NormalMap& map, glm::dvec2 uv) {
    const double x = uv.x * map.width - 0.5, y = uv.y * map.height - 0.5;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    auto at = [&](int i, int j) {
        i = std::clamp(i, 0, map.width - 1);
        j = std::clamp(j, 0, map.height - 1);
        return glm::dvec3(decodeNormal(map.texels[std::size_t(j) * std::size_t(map.width) + std::size_t(i)]));
    };
    return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) + (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

// The angle between the map's normal at its first triangle's centre and n.
double map_centre_angle(const NormalMap& map, const glm::vec3& n) {
    const glm::dvec2 centre = (glm::dvec2(map.coords[0]) + glm::dvec2(map.coords[1]) + glm::dvec2(map.coords[2])) / 3.0;
    return degreesBetween(sample(map, centre), glm::dvec3(n));
}

TEST(SurfaceBvhClosest, FindsTheBruteForceNearestTriangleAndPoint) {
    const Model sphere = sphereModel(4);
    const Primitive& p = sphere.primitives[0];
    const SurfaceBvh bvh = bvhOf(p);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
    for (int i = 0; i < 200; ++i) {
        const glm::dvec3 q(coordinate(rng), coordinate(rng), coordinate(rng));
        double brute = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < p.indices.size(); t += 3)
            brute = std::min(brute, glm::length(q - closestPointOnTriangle(q, p.positions[p.indices[t]],
                                                                           p.positions[p.indices[t + 1]], p.positions[p.indices[t + 2]])));
        const SurfaceBvh::Closest hit = bvh.closest(q);
        ASSERT_DOUBLE_EQ(hit.distance, brute);
        EXPECT_DOUBLE_EQ(glm::length(q - hit.point), hit.distance);
        // The named triangle is the one the point lies on.
        const std::uint32_t* corner = &p.indices[3 * std::size_t(hit.triangle)];
        EXPECT_NEAR(glm::length(hit.point - closestPointOnTriangle(hit.point, p.positions[corner[0]], p.positions[corner[1]],
                                                                   p.positions[corner[2]])),
                    0.0, 1e-12);
    }
}

TEST(SurfaceBvhClosest, FacingSkipsTrianglesTurnedAway) {
    // Two sheets 1e-3 apart, the upper facing +z, the lower -z (wound the other way).
    std::vector<SurfaceBvh::Triangle> triangles = {{glm::vec3(-1, -1, 0), glm::vec3(1, -1, 0), glm::vec3(0, 1, 0)},
                                                   {glm::vec3(-1, -1, -1e-3f), glm::vec3(0, 1, -1e-3f), glm::vec3(1, -1, -1e-3f)}};
    const SurfaceBvh bvh = SurfaceBvh::build(triangles, {7, 9});
    const glm::dvec3 below(0, 0, -2e-3);  // nearer the lower sheet
    EXPECT_EQ(bvh.closest(below).triangle, 9u);
    EXPECT_EQ(bvh.closest(below, {0, 0, 1}).triangle, 7u);
    EXPECT_EQ(bvh.closest(below, {0, 0, -1}).triangle, 9u);
    EXPECT_TRUE(std::isinf(bvh.closest(below, {1, 0, 0}).distance));  // none faces +x
    // Within a radius only; sides given by id override the winding.
    EXPECT_TRUE(std::isinf(bvh.closest(below, {0, 0, 1}, 1e-3).distance));
    EXPECT_EQ(bvh.closest(below, {0, 0, 1}, 3.5e-3).triangle, 7u);
    std::vector<glm::vec3> sides(10, glm::vec3(0, 0, 1));  // both face +z by their normals
    EXPECT_EQ(bvh.closest(below, {0, 0, 1}, 1.0, sides).triangle, 9u);
}

TEST(NormalMap, EncodingRoundTripsWithinHalfAStep) {
    for (const glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(-1, 0, 0), glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f))}) {
        const glm::vec3 back = decodeNormal(encodeNormal(n));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], n[k], 0.5f / 127.5f + 1e-6f);
        EXPECT_EQ(encodeNormal(n) >> 24, 0xffu);
    }
}

TEST(NormalMap, CellsHoldTheirTriangleAndAGutter) {
    const Model sphere = sphereModel(2);
    const Primitive& p = sphere.primitives[0];
    const SurfaceBvh bvh = bvhOf(p);
    const NormalMap map = bakeNormalMap({p.positions, p.normals, p.indices, &bvh, {}}, p.indices, p.normals, 8, 1.0);
    const std::size_t triangles = p.indices.size() / 3;
    ASSERT_EQ(map.coords.size(), 3 * triangles);
    ASSERT_EQ(map.texels.size(), std::size_t(map.width) * std::size_t(map.height));
    const int columns = map.width / 8;
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::dvec2 cell(double(t % std::size_t(columns)) * 8, double(t / std::size_t(columns)) * 8);
        const glm::dvec2 expected[3] = {{1, 1}, {7, 1}, {1, 7}};
        for (int k = 0; k < 3; ++k) {
            const glm::dvec2 texel(double(map.coords[3 * t + k].x) * map.width, double(map.coords[3 * t + k].y) * map.height);
            EXPECT_NEAR(texel.x, cell.x + expected[k].x, 1e-3);
            EXPECT_NEAR(texel.y, cell.y + expected[k].y, 1e-3);
        }
    }
}

// The sphere's true normal at a point is the point's direction: a check that
// shares nothing with the bake. A 20,480-triangle sphere baked onto a
// 320-triangle one: each sample inside a coarse triangle must give the
// direction of the fine surface below it, to within the 8-bit encoding and a
// fraction of a fine facet's turn (about 1.4 degrees at 5 subdivisions).
TEST(NormalMap, ACoarseSphereLevelBakesTheFineSpheresNormals) {
    const Model fine = sphereModel(5);
    const Model coarse = sphereModel(2);
    const Primitive& f = fine.primitives[0];
    const Primitive& c = coarse.primitives[0];
    // The coarse triangles as a level over their own vertices: a source of
    // fine positions plus coarse ones, so that the level indexes into it.
    std::vector<glm::vec3> positions = f.positions, normals = f.normals;
    const auto offset = static_cast<std::uint32_t>(positions.size());
    positions.insert(positions.end(), c.positions.begin(), c.positions.end());
    normals.insert(normals.end(), c.normals.begin(), c.normals.end());
    std::vector<std::uint32_t> level;
    for (std::uint32_t i : c.indices) level.push_back(i + offset);
    const SurfaceBvh bvh = bvhOf(f);
    const NormalMap map = bakeNormalMap({positions, normals, f.indices, &bvh, {}}, level, normals, 8, 0.1);
    double worst = 0.0;
    for (std::size_t t = 0; t < c.indices.size() / 3; ++t)
        for (const glm::dvec3 w : {glm::dvec3(1, 1, 1) / 3.0, glm::dvec3(0.6, 0.3, 0.1), glm::dvec3(0.1, 0.1, 0.8)}) {
            const glm::dvec2 uv = glm::dvec2(map.coords[3 * t]) * w.x + glm::dvec2(map.coords[3 * t + 1]) * w.y +
                                  glm::dvec2(map.coords[3 * t + 2]) * w.z;
            const glm::dvec3 point = glm::dvec3(positions[level[3 * t]]) * w.x + glm::dvec3(positions[level[3 * t + 1]]) * w.y +
                                     glm::dvec3(positions[level[3 * t + 2]]) * w.z;
            worst = std::max(worst, degreesBetween(sample(map, uv), point));
        }
    EXPECT_LT(worst, 1.0);
    // The coarse level's interpolated normals are radial too (on a sphere they
    // are right): the map adds almost nothing, and lod.cpp would drop it.
    EXPECT_LT(map.rmsDeviationDegrees, 1.0);
}

TEST(NormalMap, FlatShadedFacetsKeepTheirFaceNormalsAcrossACrease) {
    // Two faces meeting at a crease along the diagonal, flat shaded (their own
    // vertices and normals): each face's texels, its gutter included, decode
    // to its own plane's normal; bilinear reads anywhere inside a triangle never see the other's.
    const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(1, 1, 0.5f), d(0, 1, 0);
    const glm::vec3 n0 = glm::normalize(glm::cross(b - a, c - a)), n1 = glm::normalize(glm::cross(c - a, d - a));
    ASSERT_GT(degreesBetween(n0, n1), 30.0);
    const std::vector<glm::vec3> positions = {a, b, c, a, c, d};
    const std::vector<glm::vec3> normals = {n0, n0, n0, n1, n1, n1};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 3, 4, 5};
    const SurfaceBvh bvh = SurfaceBvh::build({{a, b, c}, {a, c, d}}, {0, 1});
    const NormalMap map = bakeNormalMap({positions, normals, indices, &bvh, {}}, indices, normals, 8, 1.0);
    for (std::size_t t = 0; t < 2; ++t) {
        const glm::dvec3 own = t == 0 ? glm::dvec3(n0) : glm::dvec3(n1);
        const glm::dvec2 c0(map.coords[3 * t]), c1(map.coords[3 * t + 1]), c2(map.coords[3 * t + 2]);
        for (const glm::dvec3 w : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::dvec3(0.5, 0.5, 0),
                                   glm::dvec3(0, 0.5, 0.5), glm::dvec3(0.5, 0, 0.5), glm::dvec3(1, 1, 1) / 3.0})
            EXPECT_LT(degreesBetween(sample(map, c0 * w.x + c1 * w.y + c2 * w.z), own), 0.6) << "triangle " << t;
    }
    EXPECT_LT(map.rmsDeviationDegrees, 0.6);  // the level's own normals are right: nothing to add
}

// A file wound against its normals (inward), and a level far from the full
// surface: the bake goes by the full triangles' normals, not their winding,
// and a search that finds nothing within its radius keeps the level's own normal.
TEST(NormalMap, WindingAgainstTheNormalsAndNothingNearby) {
    const glm::vec3 up(0, 0, 1);
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};  // wound clockwise seen from +z
    const std::vector<glm::vec3> normals(3, up);
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    const SurfaceBvh bvh = SurfaceBvh::build({{positions[0], positions[1], positions[2]}}, {0});
    const std::vector<glm::vec3> sides = triangleSides(normals, indices);
    // The level: the same triangle with its own normals tilted 30 degrees, so
    // that what the bake found (up) and what it fell back to (tilted) differ.
    const glm::vec3 tilted = glm::normalize(glm::vec3(0.577f, 0, 1));
    const std::vector<glm::vec3> own(3, tilted);
    const NormalMap bySides = bakeNormalMap({positions, normals, indices, &bvh, sides}, indices, own, 8, 1.0);
    EXPECT_LT(map_centre_angle(bySides, up), 0.6) << "the full surface's normal, found by its vertex normals' side";
    // By winding alone the full triangle faces -z, away from the level: nothing qualifies.
    const NormalMap byWinding = bakeNormalMap({positions, normals, indices, &bvh, {}}, indices, own, 8, 1.0);
    EXPECT_LT(map_centre_angle(byWinding, tilted), 0.6) << "nothing qualifies: the level's own normal";
    // A level 10 units above the full surface: a radius of 1 finds nothing, one of 20 finds it.
    std::vector<glm::vec3> all = positions, allNormals = normals;
    for (const glm::vec3& p : positions) all.push_back(p + glm::vec3(0, 0, 10));
    allNormals.insert(allNormals.end(), 3, tilted);
    const std::vector<std::uint32_t> level = {3, 4, 5};
    const NormalMap near = bakeNormalMap({all, allNormals, indices, &bvh, sides}, level, allNormals, 8, 1.0);
    EXPECT_LT(map_centre_angle(near, tilted), 0.6);
    EXPECT_LT(near.rmsDeviationDegrees, 0.6);
    const NormalMap wide = bakeNormalMap({all, allNormals, indices, &bvh, sides}, level, allNormals, 8, 20.0);
    EXPECT_LT(map_centre_angle(wide, up), 0.6);
    EXPECT_NEAR(wide.rmsDeviationDegrees, 30.0, 1.0);
}

TEST(NormalMap, BadInputGivesAnEmptyMap) {
    const Model sphere = sphereModel(1);
    const Primitive& p = sphere.primitives[0];
    const SurfaceBvh bvh = bvhOf(p);
    EXPECT_TRUE(bakeNormalMap({p.positions, p.normals, p.indices, &bvh, {}}, {}, p.normals, 8, 1.0).texels.empty());
    EXPECT_TRUE(bakeNormalMap({p.positions, p.normals, p.indices, nullptr, {}}, p.indices, p.normals, 8, 1.0).texels.empty());
    EXPECT_TRUE(bakeNormalMap({p.positions, p.normals, p.indices, &bvh, {}}, p.indices, p.normals, 2, 1.0).texels.empty());
    const std::vector<glm::vec3> tooFew(3);
    EXPECT_TRUE(bakeNormalMap({p.positions, p.normals, p.indices, &bvh, {}}, p.indices, tooFew, 8, 1.0).texels.empty());
}

TEST(NormalMapLevels, ASmoothSphereNeedsNoMapsTheBunnyDoes) {
    Model sphere = sphereModel(6);
    const LodBuildStats smooth = buildLodChains(sphere);
    ASSERT_GT(smooth.levels, 2u);
    EXPECT_EQ(smooth.normalMaps, 0u) << "a sphere's interpolated normals are its normals";
    for (const LodLevel& lod : sphere.primitives[0].lods) EXPECT_EQ(lod.normalMap, nullptr);

    if (!std::filesystem::exists(kBunny)) GTEST_SKIP() << "bunny missing (glmark2-data)";
    const Model bunny = loadModel(kBunny);
    const LodOptions defaults;
    std::size_t texels = 0;
    for (const LodLevel& lod : bunny.primitives[0].lods) {
        const bool small = lod.indices.size() / 3 <= defaults.normalMapMaxTriangles;
        EXPECT_EQ(lod.normalMap != nullptr, small) << lod.indices.size() / 3 << " triangles";
        if (!lod.normalMap) continue;
        EXPECT_GE(lod.normalMap->rmsDeviationDegrees, defaults.normalMapMinDeviationDegrees);
        EXPECT_EQ(lod.normalMap->coords.size(), lod.indices.size());
        texels += lod.normalMap->texels.size();
    }
    EXPECT_EQ(bunny.lodBuild.normalMapTexels, texels);
    EXPECT_LE(texels, defaults.normalMapBudgetTexels);
}

TEST(NormalMapLevels, TheTexelBudgetAndTheSwitchAreKept) {
    Model a = sphereModel(5);
    LodOptions options;
    options.normalMapMinDeviationDegrees = 0.0;  // every level qualifies but for the budget
    options.normalMapBudgetTexels = 2000 * 64;   // room for the coarsest levels only
    const LodBuildStats limited = buildLodChains(a, options);
    EXPECT_GT(limited.normalMaps, 0u);
    EXPECT_LE(limited.normalMapTexels, options.normalMapBudgetTexels);
    EXPECT_EQ(a.primitives[0].lods.front().normalMap, nullptr) << "the finest level is past the budget";
    EXPECT_NE(a.primitives[0].lods.back().normalMap, nullptr) << "coarsest first";

    Model b = sphereModel(5);
    options.normalMaps = false;
    EXPECT_EQ(buildLodChains(b, options).normalMaps, 0u);
}

}  // namespace
}  // namespace glserve
