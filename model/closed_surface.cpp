#include "closed_surface.h"

#include <cstring>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

namespace glserve {

std::uint64_t positionKey(const glm::vec3& v) {
    std::uint32_t bits[3];
    std::memcpy(bits, &v, sizeof bits);
    return (std::uint64_t(bits[0]) * 0x9e3779b97f4a7c15ull) ^ (std::uint64_t(bits[1]) * 0xc2b2ae3d27d4eb4full) ^ bits[2];
}

namespace {

// Each vertex's first vertex at the same exact position.
std::vector<std::uint32_t> weldedIds(std::span<const glm::vec3> positions) {
    std::unordered_map<std::uint64_t, std::uint32_t> welded;  // positionKey -> first vertex there
    std::vector<std::uint32_t> id(positions.size());
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        const auto [it, added] = welded.try_emplace(positionKey(positions[i]), i);
        // A hash collision between different positions would weld them: compare, and keep them apart.
        id[i] = positions[it->second] == positions[i] ? it->second : i;
    }
    return id;
}

std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
}

glm::dvec3 boxCentre(std::span<const glm::vec3> positions) {
    glm::dvec3 lo(positions[0]), hi(positions[0]);
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    return (lo + hi) * 0.5;
}

// Six times the signed volume of triangle t's tetrahedron with `centre`.
double sixTimesVolume(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices, std::size_t t,
                      const glm::dvec3& centre) {
    const glm::dvec3 a = glm::dvec3(positions[indices[t]]) - centre, b = glm::dvec3(positions[indices[t + 1]]) - centre,
                     c = glm::dvec3(positions[indices[t + 2]]) - centre;
    return glm::dot(a, glm::cross(b, c));
}

// isClosedSurface on vertices already welded (`id`: weldedIds of the positions).
bool closedWith(const std::vector<std::uint32_t>& id, std::span<const std::uint32_t> indices) {
    if (indices.empty()) return false;
    std::unordered_map<std::uint64_t, int> edges;  // directed (a, b): +1; its reverse: -1
    edges.reserve(indices.size());
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = id[indices[t + std::size_t(k)]], b = id[indices[t + std::size_t((k + 1) % 3)]];
            if (a == b) return false;  // a degenerate triangle: not a surface we can reason about
            const bool forward = a < b;
            int& count = edges[forward ? std::uint64_t(a) << 32 | b : std::uint64_t(b) << 32 | a];
            count += forward ? 1 : 16;  // once each way: 17
        }
    for (const auto& [edge, count] : edges)
        if (count != 17) return false;
    return true;
}

}  // namespace

bool isClosedSurface(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
    return closedWith(weldedIds(positions), indices);
}

double signedVolume(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
    if (positions.empty()) return 0.0;
    const glm::dvec3 centre = boxCentre(positions);
    double sixTimes = 0.0;  // each triangle's tetrahedron with the centre
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) sixTimes += sixTimesVolume(positions, indices, t, centre);
    return sixTimes / 6.0;
}

bool isClosedOutward(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
    // Welded once, for the closedness and the parts alike.
    const std::vector<std::uint32_t> id = weldedIds(positions);
    if (!closedWith(id, indices)) return false;
    // Each connected part on its own: a small part wound inward inside (or beside) a large one
    // wound outward would otherwise pass on the sum, and be culled where it shows.
    std::vector<std::uint32_t> parent(positions.size());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::uint32_t a = root(parent, id[indices[t]]);
        parent[root(parent, id[indices[t + 1]])] = a;
        parent[root(parent, id[indices[t + 2]])] = a;
    }
    const glm::dvec3 centre = boxCentre(positions);
    std::unordered_map<std::uint32_t, double> volume;  // by part
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
        volume[root(parent, id[indices[t]])] += sixTimesVolume(positions, indices, t, centre);
    for (const auto& [part, v] : volume)
        if (!(v > 0.0)) return false;
    return true;
}

}  // namespace glserve
