// Clusters of a large primitive's full-detail triangles, each with a bounding sphere and a normal cone, so that the renderer culls the parts of it out of view or facing away.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace glserve {

struct Primitive;

// A run of Primitive::indices (level 0) and what bounds it.
struct Cluster {
    std::uint32_t firstIndex = 0;
    std::uint32_t indexCount = 0;
    glm::vec3 center{0.0f};  // bounding sphere, model space
    float radius = 0.0f;
    // meshopt_computeClusterBounds' normal cone: every triangle faces away
    // from an eye at e when dot(normalize(apex - e), axis) >= cutoff.
    glm::vec3 coneApex{0.0f};
    glm::vec3 coneAxis{0.0f};
    float coneCutoff = 1.0f;  // 1: never culled by its cone
};

// How clusters are cut.
enum class ClusterOrder {
    // Runs of maxTriangles consecutive triangles of the file's order, which
    // stays as it is: on llvmpipe the meshlet order drew the engine's
    // close-up about 1 ms slower than its own.
    FileOrder,
    // meshopt_buildMeshlets, weighted toward tight normal cones: the primitive is reordered.
    Meshlets,
};

// Splits a primitive of at least minTriangles triangles into clusters of up
// to maxTriangles (1 to 512, meshoptimizer's limit), filling p.clusters; smaller primitives keep none. The
// triangles stay the same set, each wound as before. Deterministic. The
// defaults are what models get (LodOptions): runs of 128 in the file's order.
void buildClusters(Primitive& p, std::size_t minTriangles = 2048, std::size_t maxTriangles = 128,
                   ClusterOrder order = ClusterOrder::FileOrder);

// Whether no triangle of `cluster` can face an eye at `eye` (model space).
bool facesAway(const Cluster& cluster, const glm::dvec3& eye);

}  // namespace glserve
