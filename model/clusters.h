// Clusters of a large triangle list (a primitive's full detail or one of its levels), each with a bounding sphere and a normal cone, so that the renderer culls the parts of it out of view or facing away.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

struct Primitive;

// A run of a triangle list (Primitive::indices or LodLevel::indices) and what bounds it.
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
    // The triangles sorted along a Morton curve of their centroids (10 bits
    // an axis over the list's bounds, ties in the file's order), then runs of
    // maxTriangles: tight spheres wherever the file's own order wanders (the
    // bunny's OBJ, a simplifier's output), a cache-friendly order still.
    Morton,
    // Morton where its runs are at least kLooseOrder times tighter than the
    // file's (the sum of their bounding radii), else the file's order: a CAD
    // part's file order (one face after another) culls and draws faster than
    // the curve through it, a scanned mesh's OBJ order wanders
    // (bench/results/lod.md, "Cluster order").
    Coherent,
};

// How much looser (sum of the runs' radii) the file's order must be than the
// Morton curve's for Coherent to take the curve. The bunny's lists measure
// 1.8-6.8, the engine's parts 0.6-1.8.
inline constexpr double kLooseOrder = 2.0;

// Coherent's choice alone, for a list of any size: puts the triangles of
// `indices` along the Morton curve where runs of `runTriangles` are
// kLooseOrder times tighter so. Returns whether it reordered.
bool coherentOrder(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices, std::size_t runTriangles = 128);

// Splits a triangle list over `positions` of at least minTriangles triangles
// into clusters of up to maxTriangles (1 to 512, meshoptimizer's limit),
// in the order they lie in `indices` (which Meshlets reorders); a smaller
// list gets none. The triangles stay the same set, each wound as before.
// Deterministic. Models get runs of 128 in the Coherent order (LodOptions).
std::vector<Cluster> buildClusters(std::span<const glm::vec3> positions, std::vector<std::uint32_t>& indices,
                                   std::size_t minTriangles = 2048, std::size_t maxTriangles = 128,
                                   ClusterOrder order = ClusterOrder::FileOrder);

// The same for a primitive's level 0, filling p.clusters.
void buildClusters(Primitive& p, std::size_t minTriangles = 2048, std::size_t maxTriangles = 128,
                   ClusterOrder order = ClusterOrder::FileOrder);

// Whether no triangle of `cluster` can face an eye at `eye` (model space).
bool facesAway(const Cluster& cluster, const glm::dvec3& eye);

}  // namespace glserve
