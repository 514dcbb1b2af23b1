#include "clusters.h"

#include <algorithm>
#include <vector>

#include <meshoptimizer.h>

#include "model.h"

namespace glserve {

namespace {

constexpr std::size_t kMostTriangles = 512;  // meshopt_computeClusterBounds' and meshopt_buildMeshlets' limit

// The bounds of indices [first, first + count) of p as a cluster.
Cluster boundsOf(const Primitive& p, const std::uint32_t* indices, std::uint32_t first, std::uint32_t count) {
    const meshopt_Bounds b = meshopt_computeClusterBounds(indices + first, count, &p.positions[0].x, p.positions.size(),
                                                         sizeof(glm::vec3));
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

void fileOrderClusters(Primitive& p, std::size_t maxTriangles) {
    const std::size_t step = maxTriangles * 3;
    for (std::size_t first = 0; first < p.indices.size(); first += step) {
        const std::size_t count = std::min(step, p.indices.size() - first);
        p.clusters.push_back(boundsOf(p, p.indices.data(), static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(count)));
    }
}

}  // namespace

void buildClusters(Primitive& p, std::size_t minTriangles, std::size_t maxTriangles, ClusterOrder order) {
    p.clusters.clear();
    if (p.indices.size() / 3 < minTriangles) return;
    // meshoptimizer asserts (and Debian's build keeps its asserts) past 512 triangles a cluster.
    maxTriangles = std::clamp<std::size_t>(maxTriangles, 1, kMostTriangles);
    if (order == ClusterOrder::FileOrder) return fileOrderClusters(p, maxTriangles);
    maxTriangles = std::max<std::size_t>(4, maxTriangles / 4 * 4);  // meshopt_buildMeshlets asserts a multiple of 4
    constexpr std::size_t kMaxVertices = 255;  // meshoptimizer's limit
    const float* positions = &p.positions[0].x;
    const std::size_t bound = meshopt_buildMeshletsBound(p.indices.size(), kMaxVertices, maxTriangles);
    std::vector<meshopt_Meshlet> meshlets(bound);
    std::vector<unsigned int> meshletVertices(bound * kMaxVertices);
    std::vector<unsigned char> meshletTriangles(bound * maxTriangles * 3);
    const std::size_t count =
        meshopt_buildMeshlets(meshlets.data(), meshletVertices.data(), meshletTriangles.data(), p.indices.data(), p.indices.size(),
                              positions, p.positions.size(), sizeof(glm::vec3), kMaxVertices, maxTriangles, 0.5f);
    std::vector<std::uint32_t> reordered;
    reordered.reserve(p.indices.size());
    for (std::size_t m = 0; m < count; ++m) {
        const meshopt_Meshlet& meshlet = meshlets[m];
        const auto first = static_cast<std::uint32_t>(reordered.size());
        for (std::size_t t = 0; t < meshlet.triangle_count * 3; ++t)
            reordered.push_back(meshletVertices[meshlet.vertex_offset + meshletTriangles[meshlet.triangle_offset + t]]);
        p.clusters.push_back(boundsOf(p, reordered.data(), first, static_cast<std::uint32_t>(reordered.size()) - first));
    }
    // meshopt_buildMeshlets places every triangle; should a version ever
    // drop some (degenerate ones, say), keep the primitive whole instead.
    if (reordered.size() != p.indices.size()) {
        p.clusters.clear();
        return;
    }
    p.indices = std::move(reordered);
}

bool facesAway(const Cluster& cluster, const glm::dvec3& eye) {
    const glm::dvec3 toApex = glm::dvec3(cluster.coneApex) - eye;
    const double length = glm::length(toApex);
    if (length <= 0.0) return false;
    return glm::dot(toApex / length, glm::dvec3(cluster.coneAxis)) >= double(cluster.coneCutoff);
}

}  // namespace glserve
