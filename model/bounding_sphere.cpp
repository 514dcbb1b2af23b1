#include "bounding_sphere.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace glserve {

BoundingSphere boundingSphere(std::span<const glm::vec3> positions) {
    BoundingSphere s;
    if (positions.empty()) return s;
    glm::vec3 lo = positions[0], hi = positions[0];
    for (const glm::vec3& v : positions) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    s.center = (lo + hi) * 0.5f;
    float r2 = 0.0f;
    for (const glm::vec3& v : positions) r2 = std::max(r2, glm::dot(v - s.center, v - s.center));
    // A hair over, so that float rounding in the frustum test never cuts a vertex off.
    s.radius = std::sqrt(r2) * 1.0001f;
    return s;
}

}  // namespace glserve
