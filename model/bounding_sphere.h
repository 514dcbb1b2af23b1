// A bounding sphere of a set of positions: what frustum culling and the level-of-detail error test against.
#pragma once

#include <span>

#include <glm/vec3.hpp>

namespace glserve {

// The smallest sphere about the bounding box's centre that holds every position.
struct BoundingSphere {
    glm::vec3 center{0.0f};
    float radius = 0.0f;
};
BoundingSphere boundingSphere(std::span<const glm::vec3> positions);

}  // namespace glserve
