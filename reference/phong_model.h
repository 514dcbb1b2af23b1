// The paper's Phong illumination model in double: the CPU twin of shaders/lighting.glsl.
#pragma once

#include <glm/glm.hpp>

#include "model/frame_spec.h"

namespace glserve {

// v / |v| without overflow for huge v; `fallback` for a zero or non-finite v.
glm::dvec3 safeNormalize(const glm::dvec3& v, const glm::dvec3& fallback);

// max(R.V, 0)^n with x^0 = 1.
double specularWeight(double rDotV, double shininess);

// Ia*Ka + Id*Kd*max(N.L, 0) + Is*Ks*max(R.V, 0)^n, specular only where N.L > 0;
// `position` in eye space, `normal` unit in eye space. Unclamped.
glm::dvec3 phongLighting(const Light& light, const Material& material, const glm::dvec3& position,
                         const glm::dvec3& normal);

}  // namespace glserve
