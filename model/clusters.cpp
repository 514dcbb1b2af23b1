#include "clusters.h"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include <meshoptimizer.h>

#include "draw_order.h"
#include "model.h"

namespace glserve {

namespace {

constexpr std::size_t kMostTriangles = 512;  // meshopt_computeClusterBounds' and meshopt_buildMeshlets' limit

// The bounds of indices [first, first + count) over `positions` as a cluster.
Cluster boundsOf(std::span<const glm::vec3> positions, const std::uint32_t* indices, std::uint32_t first, std::uint32_t count) {
    const meshopt_Bounds b =
        meshopt_computeClusterBounds(indices + first, count, &positions[0].x, positions.size(), sizeof(glm::vec3));
    Cluster c;
    c.firstIndex = first;
    c.indexCount = count;
    c.center = {b.center[0], b.center[1], b.center[2]};
    c.radius = b.radius;
    c.coneApex = {b.cone_apex[0], b.cone_apex[1], b.cone_apex[2]};
    c.coneAxis = {b.cone_axis[0], b.cone_axis[1], b.cone_axis[2]};
    c.coneCutoff = b.cone_cutoff;
    return c;
}

std::vector<Cluster> fileOrderClusters(std::span<const glm::vec3> positions, const std::vector<std::uint32_t>& indices,
                                       std::size_t maxTriangles) {
    std::vector<Cluster> clusters;
    const std::size_t step = maxTriangles * 3;
    for (std::size_t first = 0; first < indices.size(); first += step) {
        const std::size_t count = std::min(step, indices.size() - first);
        clusters.push_back(boundsOf(positions, indices.data(), static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(count)));
    }
    return clusters;
}

std::vector<Cluster> meshletClusters(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices,
                                     std::size_t maxTriangles) {
    maxTriangles = std::max<std::size_t>(4, maxTriangles / 4 * 4);  // meshopt_buildMeshlets asserts a multiple of 4
    constexpr std::size_t kMaxVertices = 255;  // meshoptimizer's limit
    const std::size_t bound = meshopt_buildMeshletsBound(indices.size(), kMaxVertices, maxTriangles);
    std::vector<meshopt_Meshlet> meshlets(bound);
    std::vector<unsigned int> meshletVertices(bound * kMaxVertices);
    std::vector<unsigned char> meshletTriangles(bound * maxTriangles * 3);
    const std::size_t count =
        meshopt_buildMeshlets(meshlets.data(), meshletVertices.data(), meshletTriangles.data(), indices.data(), indices.size(),
                              &positions[0].x, positions.size(), sizeof(glm::vec3), kMaxVertices, maxTriangles, 0.5f);
    std::vector<Cluster> clusters;
    std::vector<std::uint32_t> reordered;
    reordered.reserve(indices.size());
    for (std::size_t m = 0; m < count; ++m) {
        const meshopt_Meshlet& meshlet = meshlets[m];
        const auto first = static_cast<std::uint32_t>(reordered.size());
        for (std::size_t t = 0; t < meshlet.triangle_count * 3; ++t)
            reordered.push_back(meshletVertices[meshlet.vertex_offset + meshletTriangles[meshlet.triangle_offset + t]]);
        clusters.push_back(boundsOf(positions, reordered.data(), first, static_cast<std::uint32_t>(reordered.size()) - first));
    }
    // meshopt_buildMeshlets places every triangle; should a version ever
    // drop some (degenerate ones, say), keep the list whole instead.
    if (reordered.size() != indices.size()) return {};
    indices = std::move(reordered);
    return clusters;
}

// x's low 10 bits spread to every third bit.
std::uint32_t spread3(std::uint32_t x) {
    x &= 0x3ff;
    x = (x | (x << 16)) & 0x030000ff;
    x = (x | (x << 8)) & 0x0300f00f;
    x = (x | (x << 4)) & 0x030c30c3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
}

// Reorders the triangles of `indices` along the Morton curve of their centroids.
void mortonOrder(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices) {
    const std::vector<glm::dvec3> centroids = triangleCentroids(positions, indices);
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (const glm::dvec3& c : centroids) {
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    const glm::dvec3 extent = glm::max(hi - lo, glm::dvec3(1e-300));
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(centroids.size());  // (code, triangle)
    for (std::size_t t = 0; t < centroids.size(); ++t) {
        const glm::dvec3 q = glm::clamp((centroids[t] - lo) / extent, 0.0, 1.0) * 1023.0;
        const auto axis = [&](int i) { return static_cast<std::uint32_t>(q[i] + 0.5); };
        keyed[t] = {spread3(axis(0)) | spread3(axis(1)) << 1 | spread3(axis(2)) << 2, static_cast<std::uint32_t>(t)};
    }
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::uint32_t> sorted;
    sorted.reserve(indices.size());
    for (const auto& [code, t] : keyed)
        for (std::size_t k = 0; k < 3; ++k) sorted.push_back(indices[3 * t + k]);
    indices = std::move(sorted);
}

double radiusSum(const std::vector<Cluster>& clusters) {
    double sum = 0.0;
    for (const Cluster& c : clusters) sum += c.radius;
    return sum;
}

}  // namespace

bool coherentOrder(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices, std::size_t runTriangles) {
    runTriangles = std::clamp<std::size_t>(runTriangles, 1, kMostTriangles);
    if (indices.size() / 3 < 2 * runTriangles || positions.empty()) return false;  // one run: no order to choose
    std::vector<std::uint32_t> curve = indices;
    mortonOrder(positions, curve);
    const double file = radiusSum(fileOrderClusters(positions, indices, runTriangles));
    const double morton = radiusSum(fileOrderClusters(positions, curve, runTriangles));
    if (!(file > kLooseOrder * morton)) return false;
    indices = std::move(curve);
    return true;
}

std::vector<Cluster> buildClusters(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices,
                                   std::size_t minTriangles, std::size_t maxTriangles, ClusterOrder order) {
    if (indices.size() / 3 < minTriangles || positions.empty()) return {};
    // meshoptimizer asserts (and Debian's build keeps its asserts) past 512 triangles a cluster.
    maxTriangles = std::clamp<std::size_t>(maxTriangles, 1, kMostTriangles);
    switch (order) {
    case ClusterOrder::Meshlets:
        return meshletClusters(positions, indices, maxTriangles);
    case ClusterOrder::Morton:
        mortonOrder(positions, indices);
        break;
    case ClusterOrder::Coherent:
        coherentOrder(positions, indices, maxTriangles);
        break;
    case ClusterOrder::FileOrder:
        break;
    }
    return fileOrderClusters(positions, indices, maxTriangles);
}

void buildClusters(Primitive& p, std::size_t minTriangles, std::size_t maxTriangles, ClusterOrder order) {
    p.clusters = buildClusters(p.positions, p.indices, minTriangles, maxTriangles, order);
}

bool facesAway(const Cluster& cluster, const glm::dvec3& eye) {
    const glm::dvec3 toApex = glm::dvec3(cluster.coneApex) - eye;
    const double length = glm::length(toApex);
    if (length <= 0.0) return false;
    return glm::dot(toApex / length, glm::dvec3(cluster.coneAxis)) >= double(cluster.coneCutoff);
}

}  // namespace glserve
