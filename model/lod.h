// Level of detail: each primitive's chain of simplified index lists built at load, and the per-frame choice among them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "clusters.h"

namespace glserve {

struct Model;
struct Primitive;

// How far buildLodChains goes. The halvings halve the triangles of the one
// before, levels by error fill where they cost a large error; the chain
// stops at minTriangles, when the simplifier stalls, or when the model's
// build has used its time budget (the rest keep what they have).
struct LodOptions {
    std::size_t minTriangles = 300;  // no level below about this ("a few hundred")
    int maxLevels = 16;              // coarser levels per primitive, level 0 not counted (halvings and levels by error)
    double budgetMs = 20'000.0;      // whole model; a larger one draws some primitives at full detail
    bool optimizeVertexCache = false;  // reorder every level for the post-transform cache (bench/lod measures it)
    // Give each level its own vertex normals: each kept vertex takes the
    // area-weighted mean of the full mesh's normals nearest to it (within 60
    // degrees of its own, so creases stay sharp), rather than its one point
    // sample. A coarse level's interpolated normals then follow the full
    // surface's mean shading, not its noise (bench/lod measures both).
    bool prefilterNormals = true;
    // Split each large primitive's level 0 into clusters the renderer culls
    // one by one against the frustum and by their normal cones (model/clusters.h):
    // runs of 128 triangles in the Coherent order (the file's own, or a Morton
    // curve where the file's wanders). Meshlets (reordered, up to 512) culled
    // as many of the engine close-up's triangles yet drew it slower on
    // llvmpipe than no clusters at all (bench/results/lod.md, "Culling").
    bool clusters = true;
    // The same for every coarser level of clusterMinTriangles or more, so
    // that a coarse level drawn close up (a normal-mapped one, say) is culled
    // as level 0 is; a smaller level still takes the Coherent order, which
    // lays its normal map's atlas along the surface (the atlas's cells follow
    // the triangles). bench/results/lod.md, "Clusters on every level".
    bool levelClusters = true;
    std::size_t clusterMinTriangles = 2048;  // a list smaller than this is drawn whole
    ClusterOrder clusterOrder = ClusterOrder::Coherent;       // level 0's
    ClusterOrder levelClusterOrder = ClusterOrder::Coherent;  // the coarser levels'
    std::size_t clusterTriangles = 128;  // the most a cluster holds
    // Bake each level's normal map of the full surface (model/normal_map.h)
    // where the level's own vertex normals stray from it: a coarse level then
    // shades like full detail (the bunny's level 3: 35.7 -> 44.4 dB against
    // full detail, bench/results/lod.md). A level gets one if it has at most
    // normalMapMaxTriangles triangles, the model's maps stay within
    // normalMapBudgetTexels, and the RMS angle between the level's
    // interpolated normals and the baked ones is at least
    // normalMapMinDeviationDegrees (flat CAD parts keep plain levels).
    bool normalMaps = true;
    int normalMapCellTexels = 8;
    std::size_t normalMapMaxTriangles = 20'000;
    std::size_t normalMapBudgetTexels = 8u << 20;
    double normalMapMinDeviationDegrees = 2.0;
};

struct LodBuildStats {
    double milliseconds = 0.0;
    std::size_t levels = 0;           // coarser levels built, over all primitives
    std::size_t primitivesWithLevels = 0;
    std::size_t clusters = 0;         // over all primitives (LodOptions::clusters)
    bool budgetExhausted = false;     // some primitives got fewer levels than they could have
    bool normalMapsSkipped = false;   // the time budget ran out before every level that qualified was baked
    std::size_t normalMaps = 0;       // levels with a baked normal map (LodOptions::normalMaps)
    std::size_t normalMapTexels = 0;  // over all of them
    double normalMapMilliseconds = 0.0;  // baking them (included in milliseconds)
};

// Builds every primitive's lods (meshopt_simplify from the full index list,
// at about 1/2, 1/4, 1/8 ... of its triangles, with levels by error where a
// halving costs a large error; model/lod.cpp), each with its geometric error
// in model units: the larger of meshopt's result_error (times
// meshopt_simplifyScale) and the distance between the level and the full
// surface measured both ways (a BVH of each, at their vertices and
// centroids), made non-decreasing along the chain. Replaces
// lods already there, then folds the chains into model.contentHash, so
// that the ETag changes if the simplifier does. Then, with options.clusters,
// splits each large primitive's level 0 (and with levelClusters its large
// levels) into clusters (buildClusters), and puts a smaller level in the
// Coherent order, the reordered indices folded into the hash too. Once every chain is built, bakes
// the levels' normal maps (LodOptions::normalMaps) with the time left. Deterministic.
LodBuildStats buildLodChains(Model& model, const LodOptions& options = {});

// What the projected error needs of the frame.
struct LodView {
    double heightPixels = 512.0;
    double tanHalfFov = 0.41421356;  // tan(fov / 2), fov vertical
    double nearPlane = 0.1;
};

// e * H / (2 tan(fov/2) * max(d - r, near)): the screen-space size in pixels
// of a model-space error e on a sphere of radius r whose centre is d from the eye.
double projectedErrorPixels(double error, double distance, double radius, const LodView& view);

// The coarsest level whose projected error is at most maxPixelError.
// errors[0] is level 0 (full detail, 0). They need not be in order: the
// renderer divides a normal-mapped level's (LodSettings::mappedErrorScale),
// and the scan goes from the coarsest level down.
std::size_t selectLevel(std::span<const double> errors, double distance, double radius, const LodView& view,
                        double maxPixelError);

}  // namespace glserve
