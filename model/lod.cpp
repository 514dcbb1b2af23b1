#include "lod.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <unordered_map>

#include <meshoptimizer.h>

#include "bounding_sphere.h"
#include "closed_surface.h"
#include "model.h"

namespace glserve {
namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "meshoptimizer reads packed float3 positions");

// FNV-1a continuing from `hash`, so the chains extend the model's content hash.
std::uint64_t fold(std::uint64_t hash, const void* data, std::size_t length) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < length; ++i) {
        hash ^= p[i];
        hash *= 0x100000001b3ull;
    }
    return hash;
}

// A third of each face's area to each of its corners: how much of the surface a vertex's normal stands for.
std::vector<float> cornerAreas(const Primitive& p) {
    std::vector<float> area(p.positions.size(), 0.0f);
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const glm::vec3 &a = p.positions[p.indices[t]], &b = p.positions[p.indices[t + 1]], &c = p.positions[p.indices[t + 2]];
        const float third = glm::length(glm::cross(b - a, c - a)) / 6.0f;
        for (int k = 0; k < 3; ++k) area[p.indices[t + std::size_t(k)]] += third;
    }
    return area;
}

std::uint64_t cellKey(const glm::vec3& v, float cell, int dx = 0, int dy = 0, int dz = 0) {
    auto axis = [cell](float x, int d) { return std::uint64_t(std::int64_t(std::floor(x / cell)) + d) & 0x1fffff; };
    return axis(v.x, dx) << 42 | axis(v.y, dy) << 21 | axis(v.z, dz);
}

// The level's vertex normals: every full-mesh vertex gives its area-weighted
// normal to the nearest vertex the level kept whose normal is within 60
// degrees of its own (a crease's other side is not averaged in); each kept
// vertex takes the normalized sum. Kept copies of one position (a texture
// seam) with one normal share their sums, so the seam stays invisible.
std::vector<glm::vec3> prefilteredNormals(const Primitive& p, const std::vector<float>& area,
                                          const std::vector<std::uint32_t>& level) {
    const std::size_t n = p.positions.size();
    std::vector<char> kept(n, 0);
    for (std::uint32_t i : level) kept[i] = 1;
    double edges = 0.0;
    for (std::size_t t = 0; t + 2 < level.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            edges += glm::length(p.positions[level[t + std::size_t(k)]] - p.positions[level[t + std::size_t((k + 1) % 3)]]);
    const float cell = std::max(float(edges / std::max<std::size_t>(level.size(), 1)), 1e-20f);
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    for (std::uint32_t i = 0; i < n; ++i)
        if (kept[i]) grid[cellKey(p.positions[i], cell)].push_back(i);
    std::vector<glm::vec3> sum(n, glm::vec3(0.0f));
    for (std::uint32_t i = 0; i < n; ++i) {
        if (area[i] <= 0.0f) continue;
        const glm::vec3 weighted = p.normals[i] * area[i];
        if (kept[i]) {
            sum[i] += weighted;
            continue;
        }
        std::uint32_t best = 0;
        float bestDistance = INFINITY;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = grid.find(cellKey(p.positions[i], cell, dx, dy, dz));
                    if (it == grid.end()) continue;
                    for (std::uint32_t j : it->second) {
                        const glm::vec3 d = p.positions[j] - p.positions[i];
                        const float distance = glm::dot(d, d);
                        // Ties go to the lower index, so that the result does not depend on the grid's order.
                        if (glm::dot(p.normals[j], p.normals[i]) > 0.5f &&
                            (distance < bestDistance || (distance == bestDistance && j < best))) {
                            bestDistance = distance;
                            best = j;
                        }
                    }
                }
        if (bestDistance < INFINITY) sum[best] += weighted;
    }
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> copies;
    for (std::uint32_t i = 0; i < n; ++i)
        if (kept[i]) copies[positionKey(p.positions[i])].push_back(i);
    std::vector<glm::vec3> out = p.normals;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!kept[i]) continue;
        glm::vec3 total = sum[i];
        for (std::uint32_t j : copies[positionKey(p.positions[i])])
            if (j != i && p.positions[j] == p.positions[i] && glm::dot(p.normals[j], p.normals[i]) > 0.999f) total += sum[j];
        const float length = glm::length(total);
        if (length > 1e-30f && std::isfinite(length)) out[i] = total / length;
    }
    return out;
}

// One simplification of the full index list to at most `target` indices and
// at most `relativeError` of the extent (meshopt_simplify's own measure, which
// it reports back); borders stay locked: primitives of one mesh meet there,
// and moving them would open cracks.
std::size_t simplified(const Primitive& p, std::size_t target, float relativeError, std::vector<std::uint32_t>& out,
                       float& resultError) {
    return meshopt_simplify(out.data(), p.indices.data(), p.indices.size(), &p.positions[0].x, p.positions.size(),
                            sizeof(glm::vec3), target, relativeError, meshopt_SimplifyLockBorder, &resultError);
}

struct Candidate {
    std::vector<std::uint32_t> indices;
    double error = 0.0;    // model units, meshoptimizer's
    bool halving = false;  // of the halving chain (else a level by error)
};

// The halving chain: about 1/2, 1/4, 1/8 ... of the triangles, whatever the
// error, down to about minTriangles, until the simplifier stalls.
std::vector<Candidate> halvings(const Primitive& p, const LodOptions& options, float scale,
                                std::chrono::steady_clock::time_point deadline, bool& exhausted) {
    std::vector<Candidate> out;
    std::vector<std::uint32_t> scratch(p.indices.size());
    std::size_t previous = p.indices.size();
    for (int level = 1; level <= options.maxLevels; ++level) {
        const std::size_t target = (p.indices.size() >> level) / 3 * 3;
        if (target / 3 < options.minTriangles) break;
        if (std::chrono::steady_clock::now() > deadline) {
            exhausted = true;
            break;
        }
        float relative = 0.0f;
        const std::size_t count = simplified(p, target, 1.0f, scratch, relative);  // error 1: the count decides
        // Stalled: the simplifier could not take a tenth off the level before (borders, topology).
        if (count == 0 || count >= previous - previous / 10) break;
        out.push_back({{scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(count)}, double(relative) * scale, true});
        previous = count;
    }
    return out;
}

// Levels by error within `ranges` (model units, each [low, high)): the
// fewest triangles within kFinestError * 2^(j/2) of the extent, j = 0, 1, ...,
// each kept where it takes a tenth off the one before. They fill what the
// halvings leave: below the first where its half costs a large error (a CAD
// part's thin features: the engine's parts lost their first half at up to 30
// units of a 418-unit model, while a tenth to a fifth of them goes within a
// tenth of a unit), and between two whose errors are far apart (a CAD
// part's last halvings, where whole features go at once).
constexpr float kFinestError = 1.0f / 4096.0f;
constexpr int kErrorSteps = 25;  // to the whole extent

struct ErrorRange {
    double low, high;
};

std::vector<Candidate> errorLevels(const Primitive& p, const LodOptions& options, float scale,
                                   const std::vector<ErrorRange>& ranges, std::chrono::steady_clock::time_point deadline,
                                   bool& exhausted) {
    std::vector<Candidate> out;
    std::vector<std::uint32_t> scratch(p.indices.size());
    std::size_t previous = p.indices.size();
    for (int step = 0; step < kErrorSteps; ++step) {
        const float bound = kFinestError * std::exp2(0.5f * static_cast<float>(step));
        const double units = double(bound) * scale;
        if (std::none_of(ranges.begin(), ranges.end(), [&](const ErrorRange& r) { return units >= r.low && units < r.high; }))
            continue;
        if (std::chrono::steady_clock::now() > deadline) {
            exhausted = true;
            break;
        }
        float relative = 0.0f;
        const std::size_t count = simplified(p, options.minTriangles * 3, bound, scratch, relative);
        // Too little gained at this bound: a larger one may gain more (a part's small
        // errors often stall before its thin features go).
        if (count == 0 || count >= previous - previous / 10) continue;
        out.push_back({{scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(count)}, double(relative) * scale});
        previous = count;
    }
    return out;
}

// Where the halvings leave room for levels by error: below half the first
// one's error, and between two whose errors differ by more than kErrorGap.
constexpr double kErrorGap = 4.0;

std::vector<ErrorRange> errorGaps(const std::vector<Candidate>& chain) {
    std::vector<ErrorRange> out{{0.0, chain.front().error / 2}};
    for (std::size_t k = 0; k + 1 < chain.size(); ++k)
        if (chain[k + 1].error > kErrorGap * chain[k].error)
            out.push_back({chain[k].error * std::sqrt(2.0), chain[k + 1].error / std::sqrt(2.0)});
    return out;
}

// The primitive's level-0 triangles as a BVH that names them by index, for the bake and the levels' errors.
SurfaceBvh fullSurface(const Primitive& p) {
    std::vector<SurfaceBvh::Triangle> triangles;
    std::vector<std::uint32_t> ids;
    for (std::uint32_t t = 0; 3 * std::size_t(t) + 2 < p.indices.size(); ++t) {
        const SurfaceBvh::Triangle corners{p.positions[p.indices[3 * t]], p.positions[p.indices[3 * t + 1]],
                                           p.positions[p.indices[3 * t + 2]]};
        if (glm::cross(corners[1] - corners[0], corners[2] - corners[0]) == glm::vec3(0.0f)) continue;
        triangles.push_back(corners);
        ids.push_back(t);
    }
    return SurfaceBvh::build(std::move(triangles), std::move(ids));
}

// At most about this many points of a surface are measured against the
// other (a stride through them), so that a large mesh's levels are measured
// in bounded time (the LOD build's deadline is checked between levels).
constexpr std::size_t kMeasuredPoints = std::size_t{1} << 16;

glm::dvec3 corner(const Primitive& p, const std::vector<std::uint32_t>& indices, std::size_t t, int k) {
    return glm::dvec3(p.positions[indices[3 * t + std::size_t(k)]]);
}

// Where the full surface is measured from: the vertices its triangles use
// (each once) and its triangles' centroids, every k-th so that there are at
// most kMeasuredPoints.
std::vector<glm::dvec3> surfacePoints(const Primitive& p, const std::vector<std::uint32_t>& indices) {
    std::vector<char> seen(p.positions.size(), 0);
    std::vector<std::uint32_t> used;
    for (const std::uint32_t i : indices)
        if (!seen[i]) {
            seen[i] = 1;
            used.push_back(i);
        }
    const std::size_t triangles = indices.size() / 3;
    const std::size_t stride = std::max<std::size_t>(1, (used.size() + triangles + kMeasuredPoints - 1) / kMeasuredPoints);
    std::vector<glm::dvec3> points;
    for (std::size_t k = 0; k < used.size(); k += stride) points.push_back(glm::dvec3(p.positions[used[k]]));
    for (std::size_t t = 0; t < triangles; t += stride)
        points.push_back((corner(p, indices, t, 0) + corner(p, indices, t, 1) + corner(p, indices, t, 2)) / 3.0);
    return points;
}

// Where a level is measured from: its triangles' centroids and edge
// midpoints (its vertices are the full mesh's own, on the full surface),
// every k-th triangle so that there are at most kMeasuredPoints.
std::vector<glm::dvec3> levelPoints(const Primitive& p, const std::vector<std::uint32_t>& indices) {
    const std::size_t triangles = indices.size() / 3;
    const std::size_t stride = std::max<std::size_t>(1, (4 * triangles + kMeasuredPoints - 1) / kMeasuredPoints);
    std::vector<glm::dvec3> points;
    for (std::size_t t = 0; t < triangles; t += stride) {
        const glm::dvec3 a = corner(p, indices, t, 0), b = corner(p, indices, t, 1), c = corner(p, indices, t, 2);
        points.insert(points.end(), {(a + b + c) / 3.0, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0});
    }
    return points;
}

double farthest(const SurfaceBvh& surface, const std::vector<glm::dvec3>& points) {
    double out = 0.0;
    for (const glm::dvec3& q : points) out = std::max(out, surface.distance(q));
    return out;
}

// How far a level's surface lies from the full one, both ways: the farthest
// of the full surface's points (surfacePoints) from the level's triangles,
// and of the level's points (levelPoints) from the full triangles. Not
// meshoptimizer's result_error alone: on the engine's levels the distance
// measured so was 1.1 to 4 times what it reported (about 2 as a rule), so a
// level chosen within a pixel moved its edges by two.
double measuredError(const Primitive& p, const SurfaceBvh& full, const std::vector<glm::dvec3>& fullPoints,
                     const std::vector<std::uint32_t>& level) {
    std::vector<SurfaceBvh::Triangle> triangles;
    triangles.reserve(level.size() / 3);
    for (std::size_t t = 0; t + 2 < level.size(); t += 3)
        triangles.push_back({p.positions[level[t]], p.positions[level[t + 1]], p.positions[level[t + 2]]});
    const SurfaceBvh levelSurface = SurfaceBvh::build(std::move(triangles));
    return std::max(farthest(levelSurface, fullPoints), farthest(full, levelPoints(p, level)));
}

// The candidates that make a chain: in order of size, each a tenth smaller
// than the one kept before it; then, past maxLevels, the finest levels by
// error go first (the halvings stay whole for the far views).
std::vector<Candidate> kept(std::vector<Candidate> candidates, std::size_t fullIndices, int maxLevels) {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.indices.size() > b.indices.size(); });
    std::vector<Candidate> out;
    std::size_t previous = fullIndices;
    for (Candidate& c : candidates) {
        if (c.indices.size() >= previous - previous / 10) continue;  // not a tenth coarser than the level before
        previous = c.indices.size();
        out.push_back(std::move(c));
    }
    const auto most = static_cast<std::size_t>(std::max(maxLevels, 0));
    for (auto it = out.begin(); out.size() > most && it != out.end();) it = it->halving ? it + 1 : out.erase(it);
    if (out.size() > most) out.resize(most);
    return out;
}

// Levels for one primitive: the halving chain, preceded by levels by error
// where its first level's error is large (more than twice the finest bound),
// and where two halvings' errors are far apart, each simplified from the
// full index list, each with its error measured against the full surface
// itself (measuredError), not a sum of steps. A smooth surface's chain is its
// halving chain alone (the bunny's first half costs under the finest bound).
void buildChain(Primitive& p, const LodOptions& options, std::chrono::steady_clock::time_point deadline, bool& exhausted) {
    p.lods.clear();
    const std::size_t fullIndices = p.indices.size();
    if (fullIndices / 3 < 2 * options.minTriangles || p.positions.empty()) return;
    const float scale = meshopt_simplifyScale(&p.positions[0].x, p.positions.size(), sizeof(glm::vec3));
    std::vector<Candidate> chain = halvings(p, options, scale, deadline, exhausted);
    if (chain.empty()) return;
    std::vector<Candidate> finer = errorLevels(p, options, scale, errorGaps(chain), deadline, exhausted);
    chain.insert(chain.end(), std::make_move_iterator(finer.begin()), std::make_move_iterator(finer.end()));
    chain = kept(std::move(chain), fullIndices, options.maxLevels);
    const std::vector<float> area = options.prefilterNormals ? cornerAreas(p) : std::vector<float>{};
    const SurfaceBvh full = fullSurface(p);
    const std::vector<glm::dvec3> fullPoints = surfacePoints(p, p.indices);
    double previousError = 0.0;
    for (Candidate& c : chain) {
        // A level's error is its measured distance: past the deadline the chain stops where it is.
        if (std::chrono::steady_clock::now() > deadline) {
            exhausted = true;
            break;
        }
        // A level whose surface has no area to measure against (only slivers
        // left) has no finite distance: it is not a level.
        const double measured = measuredError(p, full, fullPoints, c.indices);
        if (!std::isfinite(measured)) continue;
        LodLevel lod;
        lod.indices = std::move(c.indices);
        // The simplifier's measure of a coarser target is not always larger
        // (it stops at different collapses); the selector needs an order.
        lod.error = std::max({previousError, c.error, measured});
        previousError = lod.error;
        if (options.optimizeVertexCache)
            meshopt_optimizeVertexCache(lod.indices.data(), lod.indices.data(), lod.indices.size(), p.positions.size());
        if (options.prefilterNormals) lod.normals = prefilteredNormals(p, area, lod.indices);
        p.lods.push_back(std::move(lod));
    }
}

// Normal maps for the levels that need one (LodOptions::normalMaps), the
// model's coarsest levels first, whatever their primitive: they are the
// cheapest, and the ones drawn over the widest range of distances, so a
// budget that runs out leaves the finest levels plain.
void bakeNormalMaps(Model& model, const LodOptions& options, std::chrono::steady_clock::time_point deadline,
                    LodBuildStats& stats) {
    if (!options.normalMaps) return;
    struct Candidate {
        std::size_t primitive, level, triangles;
    };
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < model.primitives.size(); ++i)
        for (std::size_t k = 0; k < model.primitives[i].lods.size(); ++k) {
            const std::size_t triangles = model.primitives[i].lods[k].indices.size() / 3;
            if (triangles > 0 && triangles <= options.normalMapMaxTriangles) candidates.push_back({i, k, triangles});
        }
    // Stable: equal sizes keep the file's order, so the choice is deterministic.
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.triangles < b.triangles; });
    // Each primitive's full surface as a BVH and its triangles' sides, built when first needed.
    std::vector<std::optional<SurfaceBvh>> bvhs(model.primitives.size());
    std::vector<std::vector<glm::vec3>> sides(model.primitives.size());
    // Where the simplifier reports no error at all, the full surface is still
    // a rounding away: a search radius of at least this, relative to the primitive's size.
    std::vector<double> floors(model.primitives.size(), 0.0);
    const auto cell = static_cast<std::size_t>(options.normalMapCellTexels);
    for (const Candidate& candidate : candidates) {
        Primitive& p = model.primitives[candidate.primitive];
        LodLevel& lod = p.lods[candidate.level];
        const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(double(candidate.triangles))));
        const std::size_t texels = columns * ((candidate.triangles + columns - 1) / columns) * cell * cell;  // as baked
        if (stats.normalMapTexels + texels > options.normalMapBudgetTexels) break;  // the rest are larger still
        if (std::chrono::steady_clock::now() > deadline) {
            stats.normalMapsSkipped = true;
            break;
        }
        if (!bvhs[candidate.primitive]) {
            bvhs[candidate.primitive] = fullSurface(p);
            sides[candidate.primitive] = triangleSides(p.normals, p.indices);
            floors[candidate.primitive] = 1e-4 * static_cast<double>(boundingSphere(p.positions).radius);
        }
        const BakeSource source{p.positions, p.normals, p.indices, &*bvhs[candidate.primitive], sides[candidate.primitive]};
        // Four times the level's error: its surface strays at most about that
        // far from the full one, and the search stops there.
        const double floor = floors[candidate.primitive];
        auto map = std::make_shared<NormalMap>(bakeNormalMap(source, lod.indices, lod.normals.empty() ? p.normals : lod.normals,
                                                             options.normalMapCellTexels, std::max(4.0 * lod.error, floor)));
        stats.normalMapMilliseconds += map->bakeMilliseconds;
        if (map->texels.empty() || map->rmsDeviationDegrees < options.normalMapMinDeviationDegrees) continue;
        stats.normalMapTexels += map->texels.size();
        ++stats.normalMaps;
        lod.normalMap = std::move(map);
    }
}

}  // namespace

LodBuildStats buildLodChains(Model& model, const LodOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const auto deadline = start + std::chrono::microseconds(static_cast<long long>(options.budgetMs * 1000.0));
    LodBuildStats stats;
    std::uint64_t hash = model.contentHash;
    for (Primitive& p : model.primitives) {
        buildChain(p, options, deadline, stats.budgetExhausted);
        // After the chain, which is simplified from the file's order; before the
        // normal maps, whose coordinates follow each level's (reordered) indices.
        if (!options.clusters) continue;
        buildClusters(p, options.clusterMinTriangles, options.clusterTriangles, options.clusterOrder);
        if (!options.levelClusters) continue;
        for (LodLevel& lod : p.lods) {
            lod.clusters = buildClusters(p.positions, lod.indices, options.clusterMinTriangles, options.clusterTriangles,
                                         options.levelClusterOrder);
            if (lod.clusters.empty() && options.levelClusterOrder == ClusterOrder::Coherent)
                coherentOrder(p.positions, lod.indices, options.clusterTriangles);
        }
    }
    // Every chain first: maps are a refinement, and must not take the time
    // that a later primitive's levels need.
    bakeNormalMaps(model, options, deadline, stats);
    for (Primitive& p : model.primitives) {
        stats.clusters += p.clusters.size();
        for (const LodLevel& lod : p.lods) stats.clusters += lod.clusters.size();
        // With clusters level 0 goes in again: its order (Coherent, meshlets) may have changed, and the hash must follow.
        if (!p.clusters.empty()) hash = fold(hash, p.indices.data(), p.indices.size() * sizeof(std::uint32_t));
        stats.levels += p.lods.size();
        if (!p.lods.empty()) ++stats.primitivesWithLevels;
        const std::uint64_t levels = p.lods.size();
        hash = fold(hash, &levels, sizeof levels);
        for (const LodLevel& lod : p.lods) {
            hash = fold(hash, lod.indices.data(), lod.indices.size() * sizeof(std::uint32_t));
            hash = fold(hash, &lod.error, sizeof lod.error);
            hash = fold(hash, lod.normals.data(), lod.normals.size() * sizeof(glm::vec3));
            // The bake is deterministic: its inputs are already in, its parameters must be.
            const std::int64_t mapped[2] = {lod.normalMap ? 1 : 0, lod.normalMap ? lod.normalMap->cellTexels : 0};
            hash = fold(hash, mapped, sizeof mapped);
        }
    }
    model.contentHash = hash;
    stats.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

double projectedErrorPixels(double error, double distance, double radius, const LodView& view) {
    const double depth = std::max(distance - radius, view.nearPlane);
    return error * view.heightPixels / (2.0 * view.tanHalfFov * depth);
}

std::size_t selectLevel(std::span<const double> errors, double distance, double radius, const LodView& view,
                        double maxPixelError) {
    for (std::size_t level = errors.size(); level-- > 1;)
        if (projectedErrorPixels(errors[level], distance, radius, view) <= maxPixelError) return level;
    return 0;
}

}  // namespace glserve
