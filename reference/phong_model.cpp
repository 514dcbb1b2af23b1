#include "phong_model.h"

#include <algorithm>
#include <cmath>

namespace glserve {

glm::dvec3 safeNormalize(const glm::dvec3& v, const glm::dvec3& fallback) {
    const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > 0.0) || !std::isfinite(m)) return fallback;
    const glm::dvec3 s = v / m;
    return s / std::sqrt(glm::dot(s, s));
}

double specularWeight(double rDotV, double shininess) {
    if (shininess == 0.0) return 1.0;
    return rDotV > 0.0 ? std::pow(rDotV, shininess) : 0.0;
}

glm::dvec3 phongLighting(const Light& light, const Material& material, const glm::dvec3& position,
                         const glm::dvec3& normal) {
    const glm::dvec3 l = safeNormalize(light.position - position, normal);
    const glm::dvec3 v = safeNormalize(-position, glm::dvec3(0, 0, 1));
    const double nDotL = glm::dot(normal, l);
    glm::dvec3 color = light.ambient * material.ambient;
    if (nDotL > 0.0) {
        color += light.diffuse * material.diffuse * nDotL;
        const glm::dvec3 r = -l - 2.0 * glm::dot(normal, -l) * normal;  // GLSL reflect(-l, n)
        color += light.specular * material.specular * specularWeight(glm::dot(r, v), material.shininess);
    }
    return color;
}

}  // namespace glserve
