#include "surface_bvh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "model.h"

namespace glserve {
namespace {

constexpr std::uint32_t kLeafTriangles = 4;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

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


// f(t) = A t^2 + 2 B t + C, negative inside a ball or a cylinder about a
// feature of the surface: the first t >= 0 at which the moving point enters.
// A start on or inside the boundary (C <= 0) counts only if it moves inward
// by more than `inward` (B < -inward): from a contact the point may slide
// along the surface or leave it. A path that only grazes the boundary
// (discriminant within rounding of zero) does not enter.
double entryTime(double A, double B, double C, double inward) {
    if (C <= 0.0) return B < -inward ? 0.0 : kInfinity;
    if (A <= 0.0 || B >= 0.0) return kInfinity;
    const double disc = B * B - A * C;
    if (disc <= 1e-12 * B * B) return kInfinity;
    return (-B - std::sqrt(disc)) / A;
}

double sphereEntry(const glm::dvec3& a, const glm::dvec3& d, const glm::dvec3& centre, double r) {
    const glm::dvec3 m = a - centre;
    const double mm = glm::dot(m, m), dd = glm::dot(d, d);
    return entryTime(dd, glm::dot(m, d), mm - r * r, 1e-9 * std::sqrt(dd * mm));
}

// The cylinder of radius r about the segment e0 -> e1, between its ends
// (the spheres at the ends are the vertices').
double cylinderEntry(const glm::dvec3& a, const glm::dvec3& d, const glm::dvec3& e0, const glm::dvec3& e1, double r) {
    const glm::dvec3 n = e1 - e0, m = a - e0;
    const double nn = glm::dot(n, n);
    if (nn <= 0.0) return kInfinity;
    const double dd = glm::dot(d, d), nd = glm::dot(n, d), mn = glm::dot(m, n), md = glm::dot(m, d), mm = glm::dot(m, m);
    const double A = nn * dd - nd * nd, B = nn * md - mn * nd, C = nn * mm - mn * mn - r * r * nn;
    const double t = entryTime(A, B, C, 1e-9 * nn * std::sqrt(dd * mm));
    if (!(t <= 1.0)) return kInfinity;
    const double along = (mn + t * nd) / nn;
    return along >= 0.0 && along <= 1.0 ? t : kInfinity;
}

bool insideTriangle(const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& n) {
    return glm::dot(glm::cross(b - a, q - a), n) >= 0.0 && glm::dot(glm::cross(c - b, q - b), n) >= 0.0 &&
           glm::dot(glm::cross(a - c, q - c), n) >= 0.0;
}

// The slab of half-width r over the face itself (its prism).
double faceEntry(const glm::dvec3& p, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                 double r) {
    const glm::dvec3 cross = glm::cross(b - a, c - a);
    const double length = glm::length(cross);
    if (!(length > 0.0)) return kInfinity;  // a degenerate triangle: its edges and vertices stand for it
    const glm::dvec3 n = cross / length;
    const double height = glm::dot(p - a, n), speed = glm::dot(d, n);
    const double side = height >= 0.0 ? 1.0 : -1.0;
    const double toward = -side * speed;  // > 0: moving toward the plane
    const double inward = 1e-9 * glm::length(d);
    if (std::abs(height) <= r) {
        const bool over = insideTriangle(p - n * height, a, b, c, n);
        return over && toward > inward ? 0.0 : kInfinity;
    }
    if (toward <= inward) return kInfinity;
    const double t = (std::abs(height) - r) / toward;
    if (!(t <= 1.0)) return kInfinity;
    const glm::dvec3 q = p + d * t - n * (side * r);
    return insideTriangle(q, a, b, c, n) ? t : kInfinity;
}

// When the point p + t d first comes within r of the triangle: the union of
// the face's slab, the edges' cylinders and the vertices' balls is the
// triangle grown by r, and its first entry is the first of theirs.
double triangleEntry(const glm::dvec3& p, const glm::dvec3& d, const SurfaceBvh::Triangle& t, double r) {
    const glm::dvec3 a(t[0]), b(t[1]), c(t[2]);
    double first = faceEntry(p, d, a, b, c, r);
    first = std::min({first, cylinderEntry(p, d, a, b, r), cylinderEntry(p, d, b, c, r), cylinderEntry(p, d, c, a, r)});
    return std::min({first, sphereEntry(p, d, a, r), sphereEntry(p, d, b, r), sphereEntry(p, d, c, r)});
}

// The segment p + t d, t in [0, limit], against the box grown by r: whether it meets it before `limit`.
bool segmentMeetsBox(const glm::dvec3& p, const glm::dvec3& d, double limit, const glm::vec3& lo, const glm::vec3& hi,
                     double r) {
    double enter = 0.0, leave = limit;
    for (int axis = 0; axis < 3; ++axis) {
        const double low = double(lo[axis]) - r, high = double(hi[axis]) + r;
        if (d[axis] == 0.0) {
            if (p[axis] < low || p[axis] > high) return false;
            continue;
        }
        double t0 = (low - p[axis]) / d[axis], t1 = (high - p[axis]) / d[axis];
        if (t0 > t1) std::swap(t0, t1);
        enter = std::max(enter, t0);
        leave = std::min(leave, t1);
        if (enter > leave) return false;
    }
    return true;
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
    std::vector<std::uint32_t> ids;
    triangles.reserve(model.triangleCount());
    ids.reserve(model.triangleCount());
    std::uint32_t id = 0;
    for (const Primitive& p : model.primitives)
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3, ++id) {
            const Triangle t{p.positions[p.indices[i]], p.positions[p.indices[i + 1]], p.positions[p.indices[i + 2]]};
            // A triangle of no area draws nothing; it must not stop the eye either.
            if (glm::cross(glm::dvec3(t[1]) - glm::dvec3(t[0]), glm::dvec3(t[2]) - glm::dvec3(t[0])) != glm::dvec3(0.0)) {
                triangles.push_back(t);
                ids.push_back(id);
            }
        }
    return build(std::move(triangles), std::move(ids));
}

SurfaceBvh SurfaceBvh::build(std::vector<Triangle> triangles) {
    std::vector<std::uint32_t> ids(triangles.size());
    for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
    return build(std::move(triangles), std::move(ids));
}

SurfaceBvh SurfaceBvh::build(std::vector<Triangle> triangles, std::vector<std::uint32_t> ids) {
    const auto start = std::chrono::steady_clock::now();
    SurfaceBvh bvh;
    if (triangles.empty() || ids.size() != triangles.size()) return bvh;
    std::vector<glm::vec3> centroids(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i)
        centroids[i] = (triangles[i][0] + triangles[i][1] + triangles[i][2]) / 3.0f;
    std::vector<std::uint32_t> order(triangles.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    bvh.nodes_.reserve(triangles.size() + 1);  // about 0.6 a triangle with leaves of 4
    bvh.triangles_ = std::move(triangles);
    bvh.buildNode(centroids, order, 0, static_cast<std::uint32_t>(order.size()));
    std::vector<Triangle> sorted(order.size());
    std::vector<std::uint32_t> sortedIds(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        sorted[i] = bvh.triangles_[order[i]];
        sortedIds[i] = ids[order[i]];
    }
    bvh.triangles_ = std::move(sorted);
    bvh.ids_ = std::move(sortedIds);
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
    if (count <= kLeafTriangles) {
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
    return nearest(p, 0.0, std::numeric_limits<std::size_t>::max());
}

double SurfaceBvh::distanceLowerBound(const glm::dvec3& p, double slack, std::size_t maxNodes) const {
    return nearest(p, slack, maxNodes) * (1.0 - slack);
}

double SurfaceBvh::nearest(const glm::dvec3& p, double slack, std::size_t maxNodes) const {
    if (nodes_.empty()) return std::numeric_limits<double>::infinity();
    // A box is skipped once it cannot beat the best by more than `slack`:
    // what it holds is then at least (1 - slack) times the best away.
    const double keep = (1.0 - slack) * (1.0 - slack);
    double best2 = std::numeric_limits<double>::infinity();
    struct Pending {
        std::uint32_t node;
        double distance2;
    };
    Pending stack[128];
    int top = 0;
    stack[top++] = {0, squaredDistanceToBox(p, nodes_[0].min, nodes_[0].max)};
    std::size_t visited = 0;
    while (top > 0) {
        if (++visited > maxNodes) {
            // Out of budget: nothing left unvisited is nearer than its box.
            for (int i = 0; i < top; ++i) best2 = std::min(best2, stack[i].distance2);
            break;
        }
        const Pending pending = stack[--top];
        if (pending.distance2 >= best2 * keep) continue;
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
        if (far.distance2 < best2 * keep) stack[top++] = far;
        if (near.distance2 < best2 * keep) stack[top++] = near;
    }
    return std::sqrt(best2);
}

SurfaceBvh::Closest SurfaceBvh::closest(const glm::dvec3& p, const glm::dvec3& facing, double maxDistance,
                                        std::span<const glm::vec3> sides) const {
    Closest best;
    if (nodes_.empty() || !(maxDistance >= 0.0)) return best;
    const bool filtered = facing != glm::dvec3(0.0);
    // Nothing farther than maxDistance is looked at: the box test prunes it from the start.
    double best2 = std::isinf(maxDistance) ? kInfinity : std::nextafter(maxDistance * maxDistance, kInfinity);
    bool found = false;
    double bestAlignment = -kInfinity;
    const glm::dvec3 towards = filtered ? glm::normalize(facing) : glm::dvec3(0.0);
    const double tieFloor = 1e-14 * (glm::dot(p, p) + (std::isinf(maxDistance) ? 0.0 : maxDistance * maxDistance)) + 1e-300;
    auto take = [&](std::uint32_t i, const glm::dvec3& q, double d2, double alignment) {
        best2 = d2;
        best.point = q;
        best.triangle = ids_[i];
        bestAlignment = alignment;
        found = true;
    };
    auto consider = [&](std::uint32_t i) {
        const glm::dvec3 a(triangles_[i][0]), b(triangles_[i][1]), c(triangles_[i][2]);
        double alignment = 0.0;
        if (filtered) {
            const glm::dvec3 side = ids_[i] < sides.size() ? glm::dvec3(sides[ids_[i]]) : glm::cross(b - a, c - a);
            const double length = glm::length(side);
            alignment = length > 0.0 ? glm::dot(side, towards) / length : 0.0;
            if (!(alignment > 0.0)) return;
        }
        const glm::dvec3 q = closestPointOnTriangle(p, a, b, c);
        const double d2 = glm::dot(p - q, p - q);
        if (!filtered) {
            if (d2 < best2) take(i, q, d2, 0.0);
            return;
        }
        // A tie (a point on an edge two triangles share, the crease of a
        // flat-shaded part) goes to the triangle that faces most like
        // `facing`. Ties are decided within rounding: relative to the
        // distance, and, where the point lies on the surface, to its size.
        const double tie = 1e-9 * best2 + tieFloor;
        if (!found ? d2 <= best2 : (d2 < best2 - tie || (d2 <= best2 + tie && alignment > bestAlignment)))
            take(i, q, d2, alignment);
    };
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (squaredDistanceToBox(p, node.min, node.max) > best2 + 1e-9 * best2 + tieFloor) continue;  // ties stay in: see consider
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) consider(i);
            continue;
        }
        const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1, right = node.first;
        const double dl = squaredDistanceToBox(p, nodes_[left].min, nodes_[left].max);
        const double dr = squaredDistanceToBox(p, nodes_[right].min, nodes_[right].max);
        // The nearer child on top, searched first.
        if (dl <= dr) {
            stack[top++] = right;
            stack[top++] = left;
        } else {
            stack[top++] = left;
            stack[top++] = right;
        }
    }
    if (found) best.distance = std::sqrt(best2);
    return best;
}

double SurfaceBvh::sweep(const glm::dvec3& from, const glm::dvec3& to, double clearance) const {
    if (nodes_.empty()) return 1.0;
    const glm::dvec3 d = to - from;
    double first = 1.0;  // the earliest contact found so far: boxes beyond it are skipped
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (!segmentMeetsBox(from, d, first, node.min, node.max, clearance)) continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                first = std::min(first, triangleEntry(from, d, triangles_[i], clearance));
            continue;
        }
        const std::uint32_t self = static_cast<std::uint32_t>(&node - nodes_.data());
        stack[top++] = node.first;  // right
        stack[top++] = self + 1;    // left
    }
    return first;
}

}  // namespace glserve
