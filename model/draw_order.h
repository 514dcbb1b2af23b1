// The order to draw a small mesh's triangles in for a view: nearest first, so the depth test culls hidden fragments early.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

// Each triangle's centroid (triangle t is indices[3t .. 3t + 2]), in model space.
std::vector<glm::dvec3> triangleCentroids(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

// Triangle numbers sorted by their centroid's eye-space depth under
// modelView, nearest first (the eye looks down -Z: the largest z first);
// equal depths keep the given order, so one view always gives one order.
// Centroids order convex pieces well enough for the depth test to reject
// most hidden fragments; the picture stays the depth test's.
std::vector<std::uint32_t> nearestFirst(const std::vector<glm::dvec3>& centroids, const glm::dmat4& modelView);

}  // namespace glserve
