#include "draw_order.h"

#include <algorithm>
#include <numeric>

namespace glserve {

std::vector<glm::dvec3> triangleCentroids(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
    std::vector<glm::dvec3> centroids;
    centroids.reserve(indices.size() / 3);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
        centroids.push_back((glm::dvec3(positions[indices[t]]) + glm::dvec3(positions[indices[t + 1]]) +
                             glm::dvec3(positions[indices[t + 2]])) /
                            3.0);
    return centroids;
}

std::vector<std::uint32_t> nearestFirst(const std::vector<glm::dvec3>& centroids, const glm::dmat4& modelView) {
    std::vector<double> depth(centroids.size());
    for (std::size_t t = 0; t < centroids.size(); ++t) depth[t] = (modelView * glm::dvec4(centroids[t], 1.0)).z;
    std::vector<std::uint32_t> order(centroids.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return depth[a] > depth[b]; });
    return order;
}

}  // namespace glserve
