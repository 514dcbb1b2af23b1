// A model's surface as a bounding volume hierarchy over its full-detail triangles: how far a point is from it, and how far a point may move before it comes too close.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

struct Model;

// The closest point of triangle (a, b, c) to p, in double. A degenerate
// triangle (a segment or a point) gives the closest point of its edges.
glm::dvec3 closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

class SurfaceBvh {
public:
    using Triangle = std::array<glm::vec3, 3>;

    SurfaceBvh() = default;  // no surface: every distance is +infinity, every sweep completes

    // Over every primitive's level-0 triangles of non-zero area (model space),
    // a median split on the longest axis down to a few triangles a leaf. Deterministic.
    static SurfaceBvh build(const Model& model);
    static SurfaceBvh build(std::vector<Triangle> triangles);
    // `ids[i]`: what closest() names triangles[i] by (the same size).
    static SurfaceBvh build(std::vector<Triangle> triangles, std::vector<std::uint32_t> ids);

    bool empty() const { return triangles_.empty(); }
    std::size_t triangleCount() const { return triangles_.size(); }
    std::size_t nodeCount() const { return nodes_.size(); }
    double buildMilliseconds() const { return buildMs_; }

    // The distance from p to the nearest triangle (exact, in double), +infinity when empty.
    double distance(const glm::dvec3& p) const;
    // The nearest point of the surface to p and the triangle it lies on, as
    // `triangle`: ids[i] of the build that took ids, else the triangle's index
    // among those given (for build(Model): among every primitive's level-0
    // triangles, in order, degenerate ones counted). `facing` non-zero: only
    // triangles whose side has a positive dot product with it (the side a
    // baked normal map looks from), a triangle's side being sides[id] where
    // `sides` is given (its vertex normals' sum: the winding of a file may
    // disagree with its normals), else its winding normal. Only triangles
    // within maxDistance count, which also bounds the search's cost; distance
    // is +infinity when nothing qualifies. Of triangles equally near (within
    // 1e-9 relative), the one whose side is nearest `facing` is taken.
    struct Closest {
        double distance = std::numeric_limits<double>::infinity();
        glm::dvec3 point{0.0};
        std::uint32_t triangle = 0;
    };
    Closest closest(const glm::dvec3& p, const glm::dvec3& facing = glm::dvec3(0.0),
                    double maxDistance = std::numeric_limits<double>::infinity(),
                    std::span<const glm::vec3> sides = {}) const;

    // A lower bound of distance(p) for what needs no more (the near plane):
    // at least (1 - slack)^2 of it, unless the search has visited maxNodes
    // nodes first (the centre of a dome, where every triangle is about as
    // far), when it is the nearest of what it found and of the boxes left.
    double distanceLowerBound(const glm::dvec3& p, double slack = 0.01, std::size_t maxNodes = 4096) const;

    // How far along the segment from `from` to `to` a point can go before it
    // first comes within `clearance` of a triangle: the first t in [0, 1] at
    // which it enters the surface grown by `clearance` (each triangle's face
    // slab, edge cylinders and vertex balls, exactly), 1 when it never does.
    // A point that starts on that boundary may slide along it or leave it;
    // only a move inward stops it at 0.
    double sweep(const glm::dvec3& from, const glm::dvec3& to, double clearance) const;

private:
    friend struct ModelCodec;  // the baked file writes and reads these parts as they are
    struct Node {
        glm::vec3 min{0.0f}, max{0.0f};
        std::uint32_t first = 0;  // leaf: its first triangle; inner: its right child (the left one is the next node)
        std::uint32_t count = 0;  // triangles in a leaf, 0 for an inner node
    };

    double nearest(const glm::dvec3& p, double slack, std::size_t maxNodes) const;
    std::uint32_t buildNode(const std::vector<glm::vec3>& centroids, std::vector<std::uint32_t>& order, std::uint32_t first,
                            std::uint32_t count);

    std::vector<Triangle> triangles_;  // reordered so that each leaf's are contiguous
    std::vector<std::uint32_t> ids_;   // by triangles_: the triangle's index as given to build
    std::vector<Node> nodes_;          // nodes_[0] is the root
    double buildMs_ = 0.0;
};

}  // namespace glserve
