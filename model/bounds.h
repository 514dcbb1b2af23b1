// Axis-aligned bounds of a model's positions; the camera is fitted to their sphere.
#pragma once

#include <glm/glm.hpp>

namespace glserve {

struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    glm::dvec3 center() const { return (min + max) * 0.5; }
    double radius() const { return glm::length(max - min) * 0.5; }
};

}  // namespace glserve
