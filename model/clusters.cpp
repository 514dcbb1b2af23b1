#include "clusters.h"

#include <algorithm>
#include <vector>

#include <meshoptimizer.h>

#include "model.h"

namespace glserve {

void buildClusters(Primitive& p, std::size_t minTriangles, std::size_t maxTriangles) {
    p.clusters.clear();
    if (p.indices.size() / 3 < minTriangles) return;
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
        Cluster c;
        c.firstIndex = static_cast<std::uint32_t>(reordered.size());
        for (std::size_t t = 0; t < meshlet.triangle_count * 3; ++t)
            reordered.push_back(meshletVertices[meshlet.vertex_offset + meshletTriangles[meshlet.triangle_offset + t]]);
        c.indexCount = static_cast<std::uint32_t>(reordered.size()) - c.firstIndex;
        const meshopt_Bounds b = meshopt_computeClusterBounds(reordered.data() + c.firstIndex, c.indexCount, positions,
                                                             p.positions.size(), sizeof(glm::vec3));
        c.center = {b.center[0], b.center[1], b.center[2]};
        c.radius = b.radius;
        c.coneApex = {b.cone_apex[0], b.cone_apex[1], b.cone_apex[2]};
        c.coneAxis = {b.cone_axis[0], b.cone_axis[1], b.cone_axis[2]};
        c.coneCutoff = b.cone_cutoff;
        p.clusters.push_back(c);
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
