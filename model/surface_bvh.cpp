#include "surface_bvh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "model.h"

namespace glserve {
namespace {

constexpr std::uint32_t kLeafTriangles = 4;
constexpr int kMaxSweepSteps = 512;

glm::dvec3 closestPointOnSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 ab = b - a;
    const double length2 = glm::dot(ab, ab);
    if (length2 <= 0.0) return a;
    return a + ab * std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0);
}

double squaredDistanceToBox(const glm::dvec3& p, const glm::vec3& lo, const glm::vec3& hi) {
    const glm::dvec3 below = glm::max(glm::dvec3(lo) - p, glm::dvec3(0.0));
    const glm::dvec3 above = glm::max(p - glm::dvec3(hi), glm::dvec3(0.0));
    const glm::dvec3 outside = below + above;  // at most one of the two is non-zero per axis
    return glm::dot(outside, outside);
}

double squaredDistanceToTriangle(const glm::dvec3& p, const SurfaceBvh::Triangle& t) {
    const glm::dvec3 q = closestPointOnTriangle(p, t[0], t[1], t[2]);
    return glm::dot(p - q, p - q);
}

}  // namespace

glm::dvec3 closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a;
    const glm::dvec3 n = glm::cross(ab, ac);
    // A sliver whose area vanishes against its sides has no plane to project
    // on: the barycentric divisions below would be 0/0.
    if (glm::dot(n, n) <= 1e-24 * glm::dot(ab, ab) * glm::dot(ac, ac)) {
        const glm::dvec3 candidates[3] = {closestPointOnSegment(p, a, b), closestPointOnSegment(p, b, c),
                                          closestPointOnSegment(p, c, a)};
        glm::dvec3 best = candidates[0];
        for (const glm::dvec3& q : candidates)
            if (glm::dot(p - q, p - q) < glm::dot(p - best, p - best)) best = q;
        return best;
    }
    // Which Voronoi region of the triangle p projects into: a vertex, an edge, or the face.
    const glm::dvec3 ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double inverse = 1.0 / (va + vb + vc);
    return a + ab * (vb * inverse) + ac * (vc * inverse);
}

SurfaceBvh SurfaceBvh::build(const Model& model) {
    std::vector<Triangle> triangles;
    triangles.reserve(model.triangleCount());
    for (const Primitive& p : model.primitives)
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
            triangles.push_back({p.positions[p.indices[i]], p.positions[p.indices[i + 1]], p.positions[p.indices[i + 2]]});
    return build(std::move(triangles));
}

SurfaceBvh SurfaceBvh::build(std::vector<Triangle> triangles) {
    const auto start = std::chrono::steady_clock::now();
    SurfaceBvh bvh;
    if (triangles.empty()) return bvh;
    std::vector<glm::vec3> centroids(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i)
        centroids[i] = (triangles[i][0] + triangles[i][1] + triangles[i][2]) / 3.0f;
    std::vector<std::uint32_t> order(triangles.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    bvh.nodes_.reserve(2 * triangles.size() / kLeafTriangles + 1);
    bvh.triangles_ = std::move(triangles);
    bvh.buildNode(centroids, order, 0, static_cast<std::uint32_t>(order.size()));
    std::vector<Triangle> sorted(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = bvh.triangles_[order[i]];
    bvh.triangles_ = std::move(sorted);
    bvh.buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return bvh;
}

std::uint32_t SurfaceBvh::buildNode(const std::vector<glm::vec3>& centroids, std::vector<std::uint32_t>& order,
                                    std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Node node;
    node.min = glm::vec3(std::numeric_limits<float>::infinity());
    node.max = -node.min;
    glm::vec3 centroidMin = node.min, centroidMax = node.max;
    for (std::uint32_t i = first; i < first + count; ++i) {
        for (const glm::vec3& v : triangles_[order[i]]) {
            node.min = glm::min(node.min, v);
            node.max = glm::max(node.max, v);
        }
        centroidMin = glm::min(centroidMin, centroids[order[i]]);
        centroidMax = glm::max(centroidMax, centroids[order[i]]);
    }
    const glm::vec3 extent = centroidMax - centroidMin;
    if (count <= kLeafTriangles || std::max({extent.x, extent.y, extent.z}) <= 0.0f) {
        node.first = first;
        node.count = count;
        nodes_[index] = node;
        return index;
    }
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    // Ties broken by the triangle's index, so the tree does not depend on the
    // standard library's nth_element.
    std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                     [&](std::uint32_t l, std::uint32_t r) {
                         return centroids[l][axis] != centroids[r][axis] ? centroids[l][axis] < centroids[r][axis] : l < r;
                     });
    buildNode(centroids, order, first, half);  // lands at index + 1
    node.first = buildNode(centroids, order, first + half, count - half);
    node.count = 0;
    nodes_[index] = node;
    return index;
}

double SurfaceBvh::distance(const glm::dvec3& p) const {
    if (nodes_.empty()) return std::numeric_limits<double>::infinity();
    double best2 = std::numeric_limits<double>::infinity();
    struct Pending {
        std::uint32_t node;
        double distance2;
    };
    Pending stack[128];
    int top = 0;
    stack[top++] = {0, squaredDistanceToBox(p, nodes_[0].min, nodes_[0].max)};
    while (top > 0) {
        const Pending pending = stack[--top];
        if (pending.distance2 >= best2) continue;
        const Node& node = nodes_[pending.node];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                best2 = std::min(best2, squaredDistanceToTriangle(p, triangles_[i]));
            continue;
        }
        const std::uint32_t leftIndex = pending.node + 1, rightIndex = node.first;
        Pending near{leftIndex, squaredDistanceToBox(p, nodes_[leftIndex].min, nodes_[leftIndex].max)};
        Pending far{rightIndex, squaredDistanceToBox(p, nodes_[rightIndex].min, nodes_[rightIndex].max)};
        if (far.distance2 < near.distance2) std::swap(near, far);
        // The nearer one on top: it is searched first and shrinks best2 for the other.
        if (far.distance2 < best2) stack[top++] = far;
        if (near.distance2 < best2) stack[top++] = near;
    }
    return std::sqrt(best2);
}

double SurfaceBvh::sweep(const glm::dvec3& from, const glm::dvec3& to, double clearance) const {
    if (nodes_.empty()) return 1.0;
    const double length = glm::length(to - from);
    // Within this of the clearance the point counts as touching: the steps
    // shrink geometrically toward a contact and would never quite reach it.
    const double tolerance = std::max(clearance * 1e-3, 1e-12 * (glm::length(from) + length));
    double t = 0.0;
    for (int step = 0; step < kMaxSweepSteps; ++step) {
        const double gap = distance(from + (to - from) * t) - clearance;
        if (gap < 0.0) return step == 0 ? 0.0 : t;
        if (length <= 0.0) return 1.0;
        // Nothing lies within `gap` of the point's clearance sphere: the next
        // `gap` of the segment keeps the clearance.
        if (t + gap / length >= 1.0) return 1.0;
        if (gap <= tolerance) return t;
        t += gap / length;
    }
    return t;  // a long graze past a surface: stop short, which is safe
}

}  // namespace glserve
