#include "feature_edges.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace glserve {
namespace {

// welded[i]: the first index whose position equals positions[i] exactly (in
// order of points, so `points` lists each distinct position once).
std::vector<std::uint32_t> weld(std::span<const glm::vec3> positions, std::vector<glm::vec3>& points) {
    std::vector<std::uint32_t> order(positions.size());
    std::iota(order.begin(), order.end(), 0u);
    auto key = [&](std::uint32_t i) { return std::tuple(positions[i].x, positions[i].y, positions[i].z); };
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) { return key(l) < key(r); });
    std::vector<std::uint32_t> welded(positions.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        if (k == 0 || key(order[k]) != key(order[k - 1])) points.push_back(positions[order[k]]);
        welded[order[k]] = static_cast<std::uint32_t>(points.size() - 1);
    }
    return welded;
}

// One face's side: the welded ends (lo < hi) and the vertices it used for them.
struct HalfEdge {
    std::uint32_t lo, hi;          // welded
    std::uint32_t vertexLo, vertexHi;  // the positions' own indices
    std::uint32_t face;
    bool operator<(const HalfEdge& o) const { return std::tie(lo, hi, face) < std::tie(o.lo, o.hi, o.face); }
};

}  // namespace

FeatureEdges::FeatureEdges(std::span<const glm::vec3> positions, const std::vector<std::span<const std::uint32_t>>& levels) {
    const std::vector<std::uint32_t> welded = weld(positions, points_);
    for (const std::span<const std::uint32_t> indices : levels) {
        if (indices.size() % 3 != 0) throw std::invalid_argument("FeatureEdges: an index list is not whole triangles");
        Level& level = levels_.emplace_back();
        std::vector<HalfEdge> halves;
        halves.reserve(indices.size());
        for (std::size_t t = 0; t < indices.size(); t += 3) {
            std::array<std::uint32_t, 3> v{}, w{};
            for (int c = 0; c < 3; ++c) {
                v[c] = indices[t + c];
                if (v[c] >= positions.size()) throw std::invalid_argument("FeatureEdges: an index is past the positions");
                w[c] = welded[v[c]];
            }
            const glm::vec3 normal = glm::cross(points_[w[1]] - points_[w[0]], points_[w[2]] - points_[w[0]]);
            if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || normal == glm::vec3(0.0f)) continue;
            const auto face = static_cast<std::uint32_t>(level.faceNormals.size());
            level.faceNormals.push_back(normal);
            for (int c = 0; c < 3; ++c) {
                const int d = (c + 1) % 3;
                if (w[c] < w[d]) halves.push_back({w[c], w[d], v[c], v[d], face});
                else halves.push_back({w[d], w[c], v[d], v[c], face});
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
            else level.seams.push_back({first.lo, first.hi, first.face, first.face});
            begin = end;
        }
    }
}

std::size_t FeatureEdges::edgeCount() const {
    std::size_t count = 0;
    for (const Level& level : levels_) count += level.seams.size() + level.smooth.size();
    return count;
}

void FeatureEdges::appendVisible(std::size_t levelIndex, const glm::dvec3& eye, std::vector<glm::vec3>& out) const {
    const Level& level = levels_.at(levelIndex);
    auto append = [&](const Edge& e) {
        const glm::vec3 a = points_[e.a], b = points_[e.b];
        out.insert(out.end(), {a, b, b, a});
    };
    for (const Edge& e : level.seams) append(e);
    const glm::vec3 eyeF(eye);
    for (const Edge& e : level.smooth) {
        // Both faces hold point a: the sign of each normal against a's view vector says which way it turns.
        const glm::vec3 view = eyeF - points_[e.a];
        const bool front0 = glm::dot(level.faceNormals[e.face0], view) > 0.0f;
        const bool front1 = glm::dot(level.faceNormals[e.face1], view) > 0.0f;
        if (front0 != front1) append(e);
    }
}

}  // namespace glserve
