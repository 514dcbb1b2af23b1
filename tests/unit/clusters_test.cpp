// Clusters of a large primitive (model/clusters.h): the same triangles, each wound as before, in
// contiguous runs with bounds that hold them; the normal cone's test by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "model/clusters.h"
#include "model/model.h"
#include "testing/shape_gen.h"

namespace glserve {
namespace {

// Each triangle rotated so that its smallest index leads: the same triangle, the same winding.
std::vector<std::array<std::uint32_t, 3>> canonicalTriangles(const std::vector<std::uint32_t>& indices) {
    std::vector<std::array<std::uint32_t, 3>> out;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        std::array<std::uint32_t, 3> t{indices[i], indices[i + 1], indices[i + 2]};
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// The clusters are contiguous runs of p.indices, in order, none over maxTriangles, each within its sphere.
void expectContiguousBoundedRuns(const Primitive& p, std::uint32_t maxTriangles) {
    std::uint32_t next = 0;
    for (const Cluster& c : p.clusters) {
        EXPECT_EQ(c.firstIndex, next);
        EXPECT_LE(c.indexCount, maxTriangles * 3);
        next += c.indexCount;
        for (std::uint32_t i = c.firstIndex; i < c.firstIndex + c.indexCount; ++i)
            EXPECT_LE(glm::length(p.positions[p.indices[i]] - c.center), c.radius * 1.0001f + 1e-6f);
    }
    EXPECT_EQ(next, p.indices.size());
}

TEST(Clusters, KeepEveryTriangleAndItsWindingInContiguousBoundedRuns) {
    Primitive p = subdividedSphere(5);  // 20,480 triangles
    const auto before = canonicalTriangles(p.indices);
    buildClusters(p, 2048, 512, ClusterOrder::Meshlets);
    ASSERT_GT(p.clusters.size(), 40u);
    EXPECT_EQ(canonicalTriangles(p.indices), before);
    expectContiguousBoundedRuns(p, 512);
}

TEST(Clusters, FileOrderRunsKeepTheIndicesAsTheyAre) {
    Primitive p = subdividedSphere(5);  // 20,480 triangles
    const std::vector<std::uint32_t> before = p.indices;
    buildClusters(p, 2048, 128, ClusterOrder::FileOrder);
    EXPECT_EQ(p.indices, before);
    ASSERT_EQ(p.clusters.size(), 20480u / 128);
    expectContiguousBoundedRuns(p, 128);
    for (const Cluster& c : p.clusters) EXPECT_EQ(c.indexCount, 128u * 3);
    // A last run shorter than the rest; past meshoptimizer's 512, runs of 512.
    Primitive q = subdividedSphere(5);
    buildClusters(q, 2048, 500, ClusterOrder::FileOrder);
    ASSERT_EQ(q.clusters.size(), 41u);
    EXPECT_EQ(q.clusters.back().indexCount, (20480u - 40 * 500) * 3);
    buildClusters(q, 2048, 100'000, ClusterOrder::FileOrder);
    EXPECT_EQ(q.clusters.size(), 40u);
    for (const std::size_t odd : {std::size_t{100'000}, std::size_t{130}, std::size_t{1}}) {
        buildClusters(q, 2048, odd, ClusterOrder::Meshlets);  // meshoptimizer's limits kept, no assert
        EXPECT_FALSE(q.clusters.empty());
    }
    // What the renderer relies on: a cluster that faces away holds no triangle facing the eye.
    std::size_t culled = 0;
    for (const glm::dvec3 eye : {glm::dvec3(0, 0, 100), glm::dvec3(3, -2, 1.5), glm::dvec3(-1.2, 0.1, 0)})
        for (const Cluster& c : p.clusters) {
            if (!facesAway(c, eye)) continue;
            ++culled;
            for (std::uint32_t i = c.firstIndex; i < c.firstIndex + c.indexCount; i += 3) {
                const glm::dvec3 a(p.positions[p.indices[i]]), b(p.positions[p.indices[i + 1]]), d(p.positions[p.indices[i + 2]]);
                EXPECT_LE(glm::dot(glm::cross(b - a, d - a), eye - a), 0.0);
            }
        }
    EXPECT_GT(culled, 20u) << "the sphere's far side: runs of its order face away";
}

// A shuffled sphere: its triangles in an order that wanders over the whole surface.
Primitive shuffledSphere() {
    Primitive p = subdividedSphere(5);
    std::vector<std::uint32_t> shuffled;
    const std::size_t triangles = p.indices.size() / 3;
    for (std::size_t k = 0; k < triangles; ++k) {
        const std::size_t t = (k * 7919) % triangles;  // 7919 is prime and coprime with 20480
        shuffled.insert(shuffled.end(), p.indices.begin() + std::ptrdiff_t(3 * t), p.indices.begin() + std::ptrdiff_t(3 * t + 3));
    }
    p.indices = std::move(shuffled);
    return p;
}

double radiusSum(const std::vector<Cluster>& clusters) {
    double sum = 0.0;
    for (const Cluster& c : clusters) sum += c.radius;
    return sum;
}

TEST(Clusters, MortonOrderKeepsTheTrianglesAndTightensAWanderingOrder) {
    Primitive file = shuffledSphere();
    Primitive morton = file;
    buildClusters(file, 2048, 128, ClusterOrder::FileOrder);
    buildClusters(morton, 2048, 128, ClusterOrder::Morton);
    EXPECT_EQ(canonicalTriangles(morton.indices), canonicalTriangles(file.indices));
    expectContiguousBoundedRuns(morton, 128);
    // Each shuffled run spans the unit sphere (radius sum 165 over 160 runs), a curve's a third of it (measured 2.9x).
    EXPECT_LT(radiusSum(morton.clusters) * 2.5, radiusSum(file.clusters));
}

TEST(Clusters, CoherentTakesTheCurveOnlyWhereTheFilesOrderWanders) {
    Primitive wandering = shuffledSphere();
    const auto before = canonicalTriangles(wandering.indices);
    EXPECT_TRUE(coherentOrder(wandering.positions, wandering.indices));
    EXPECT_EQ(canonicalTriangles(wandering.indices), before);
    // The sphere as built goes band by band, already as tight as the curve: kept.
    Primitive banded = subdividedSphere(5);
    const std::vector<std::uint32_t> order = banded.indices;
    EXPECT_FALSE(coherentOrder(banded.positions, banded.indices));
    EXPECT_EQ(banded.indices, order);
    buildClusters(banded, 2048, 128, ClusterOrder::Coherent);
    EXPECT_EQ(banded.indices, order);
    // Too few triangles for two runs: nothing to choose.
    Primitive small = subdividedSphere(2);
    const std::vector<std::uint32_t> few = small.indices;
    EXPECT_FALSE(coherentOrder(small.positions, small.indices, 200));
    EXPECT_EQ(small.indices, few);
}

TEST(Clusters, SmallPrimitivesKeepTheirOrder) {
    Primitive p = subdividedSphere(2);  // 320 triangles
    const std::vector<std::uint32_t> before = p.indices;
    buildClusters(p);
    EXPECT_TRUE(p.clusters.empty());
    EXPECT_EQ(p.indices, before);
}

TEST(Clusters, TheConeCullsOnlyWhatFacesAway) {
    Cluster c;  // a patch facing +Z at the origin, normals within 10 degrees of the axis
    c.coneApex = {0, 0, 0};
    c.coneAxis = {0, 0, 1};  // the faces' mean normal
    c.coneCutoff = 0.17f;    // sin(10 degrees): meshopt_computeClusterBounds' cutoff for that spread
    EXPECT_TRUE(facesAway(c, {0, 0, -5}));   // seen from behind
    EXPECT_FALSE(facesAway(c, {0, 0, 5}));   // from the front
    EXPECT_FALSE(facesAway(c, {5, 0, -0.1})); // almost edge-on: some face may show
    Primitive sphere = subdividedSphere(5);
    buildClusters(sphere, 2048, 512, ClusterOrder::Meshlets);
    // From far down +Z the far side of the sphere faces away, the near side does not.
    int away = 0, toward = 0;
    for (const Cluster& k : sphere.clusters) {
        if (!facesAway(k, {0, 0, 100})) continue;
        (k.center.z < 0 ? away : toward) += 1;
    }
    EXPECT_GT(away, 0);
    EXPECT_EQ(toward, 0);
}

}  // namespace
}  // namespace glserve
