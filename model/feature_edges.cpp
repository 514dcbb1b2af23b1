#include "feature_edges.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace glserve {
namespace {

// classes[i]: the class of vertex i among the classes of vertices with equal
// keys (exact values), numbered in key order; `first` lists a member of each.
template <typename Key>
std::vector<std::uint32_t> classesBy(std::size_t count, Key key, std::vector<std::uint32_t>& first) {
    std::vector<std::uint32_t> order(count);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) { return key(l) < key(r); });
    std::vector<std::uint32_t> classes(count);
    for (std::size_t k = 0; k < order.size(); ++k) {
        if (k == 0 || key(order[k]) != key(order[k - 1])) first.push_back(order[k]);
        classes[order[k]] = static_cast<std::uint32_t>(first.size() - 1);
    }
    return classes;
}

// One face's side: the welded ends (lo < hi) and the attribute classes of the vertices it used for them.
struct HalfEdge {
    std::uint32_t lo, hi;              // welded by position
    std::uint32_t vertexLo, vertexHi;  // welded by position, normal and texture coordinate
    std::uint32_t face;
    bool operator<(const HalfEdge& o) const { return std::tie(lo, hi, face) < std::tie(o.lo, o.hi, o.face); }
};

}  // namespace

FeatureEdges::FeatureEdges(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                           std::span<const glm::vec2> texCoords,
                           const std::vector<std::span<const std::uint32_t>>& levels) {
    if ((!normals.empty() && normals.size() != positions.size()) || (!texCoords.empty() && texCoords.size() != positions.size()))
        throw std::invalid_argument("FeatureEdges: normals and texture coordinates must be one per position, or none");
    for (const glm::vec3& p : positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))  // the sort below needs an order
            throw std::invalid_argument("FeatureEdges: a position is not finite");
    std::vector<std::uint32_t> firsts;
    const std::vector<std::uint32_t> welded = classesBy(
        positions.size(), [&](std::uint32_t i) { return std::tuple(positions[i].x, positions[i].y, positions[i].z); }, firsts);
    for (const std::uint32_t i : firsts) points_.push_back(positions[i]);
    // Vertices that repeat one another (a file without indices lists every
    // corner anew) are one vertex to the colour: only a change of normal or
    // texture coordinate across an edge makes it a seam.
    const glm::vec3 noNormal(0.0f);
    const glm::vec2 noTexCoord(0.0f);
    std::vector<std::uint32_t> unused;
    const std::vector<std::uint32_t> vertexClass = classesBy(
        positions.size(),
        [&](std::uint32_t i) {
            const glm::vec3& n = normals.empty() ? noNormal : normals[i];
            const glm::vec2& t = texCoords.empty() ? noTexCoord : texCoords[i];
            return std::tuple(welded[i], n.x, n.y, n.z, t.x, t.y);
        },
        unused);
    for (const std::span<const std::uint32_t> indices : levels) levels_.push_back(buildLevel(indices, welded, vertexClass));
}

FeatureEdges::Level FeatureEdges::buildLevel(std::span<const std::uint32_t> indices, const std::vector<std::uint32_t>& welded,
                                             const std::vector<std::uint32_t>& vertexClass) const {
    if (indices.size() % 3 != 0) throw std::invalid_argument("FeatureEdges: an index list is not whole triangles");
    Level level;
    std::vector<HalfEdge> halves;
    halves.reserve(indices.size());
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        std::array<std::uint32_t, 3> v{}, w{};
        for (int c = 0; c < 3; ++c) {
            v[c] = indices[t + c];
            if (v[c] >= welded.size()) throw std::invalid_argument("FeatureEdges: an index is past the positions");
            w[c] = welded[v[c]];
        }
        const glm::vec3 normal = glm::cross(points_[w[1]] - points_[w[0]], points_[w[2]] - points_[w[0]]);
        if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || normal == glm::vec3(0.0f)) continue;
        const auto face = static_cast<std::uint32_t>(level.faceNormals.size());
        level.faceNormals.push_back(normal);
        for (int c = 0; c < 3; ++c) {
            const int d = (c + 1) % 3;
            const std::uint32_t a = vertexClass[v[c]], b = vertexClass[v[d]];
            if (w[c] < w[d]) halves.push_back({w[c], w[d], a, b, face});
            else halves.push_back({w[d], w[c], b, a, face});
        }
    }
    std::sort(halves.begin(), halves.end());
    for (std::size_t begin = 0; begin < halves.size();) {
        std::size_t end = begin + 1;
        while (end < halves.size() && halves[end].lo == halves[begin].lo && halves[end].hi == halves[begin].hi) ++end;
        const HalfEdge& first = halves[begin];
        const bool sharedVertices = end - begin == 2 && halves[begin + 1].vertexLo == first.vertexLo &&
                                    halves[begin + 1].vertexHi == first.vertexHi;
        if (sharedVertices) level.smooth.push_back({first.lo, first.hi, first.face, halves[begin + 1].face});
        else if (end - begin > 2) level.seams.push_back({first.lo, first.hi, first.face, kAnyFace});  // a fin: never culled
        else level.seams.push_back({first.lo, first.hi, first.face, halves[end - 1].face});
        begin = end;
    }
    return level;
}

std::size_t FeatureEdges::edgeCount() const {
    std::size_t count = 0;
    for (const Level& level : levels_) count += level.seams.size() + level.smooth.size();
    return count;
}

void FeatureEdges::appendVisible(std::size_t levelIndex, const glm::dvec3& eye, bool backFacesCulled,
                                 EdgeLines& out) const {
    const Level& level = levels_.at(levelIndex);
    const glm::vec3 eyeF(eye);
    // Both faces hold point a: the sign of each normal against a's view vector says which way it turns.
    auto fronts = [&](const Edge& e, std::uint32_t face) {
        return face == kAnyFace || glm::dot(level.faceNormals[face], eyeF - points_[e.a]) > 0.0f;
    };
    auto append = [&](const Edge& e) {
        if (out.lines() >= out.maxLines) {
            out.overflowed = true;
            return;
        }
        const glm::vec3 a = points_[e.a], b = points_[e.b];
        out.points.insert(out.points.end(), {a, b, b, a});
    };
    for (const Edge& e : level.seams) {
        if (out.overflowed) return;
        // Where back faces are culled, a seam between two faces turned away has nothing drawn on either side.
        if (!backFacesCulled || fronts(e, e.face0) || fronts(e, e.face1)) append(e);
    }
    for (const Edge& e : level.smooth) {
        if (out.overflowed) return;
        if (fronts(e, e.face0) != fronts(e, e.face1)) append(e);
    }
}

}  // namespace glserve
