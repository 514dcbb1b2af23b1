#include "shape_gen.h"

#include <cmath>
#include <unordered_map>

namespace glserve {

Primitive subdividedSphere(int subdivisions) {
    Primitive p;
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    for (const glm::vec3& v : {glm::vec3(-1, t, 0), glm::vec3(1, t, 0), glm::vec3(-1, -t, 0), glm::vec3(1, -t, 0),
                               glm::vec3(0, -1, t), glm::vec3(0, 1, t), glm::vec3(0, -1, -t), glm::vec3(0, 1, -t),
                               glm::vec3(t, 0, -1), glm::vec3(t, 0, 1), glm::vec3(-t, 0, -1), glm::vec3(-t, 0, 1)})
        p.positions.push_back(glm::normalize(v));
    p.indices = {0, 11, 5, 0, 5,  1,  0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11, 4,  11, 10, 2,  10, 7, 6, 7, 1, 8,
                 3, 9,  4, 3, 4,  2,  3, 2, 6, 3, 6,  8,  3, 8,  9,  4, 9, 5, 2, 4,  11, 6,  2,  10, 8,  6, 7, 9, 8, 1};
    for (int level = 0; level < subdivisions; ++level) {
        std::unordered_map<std::uint64_t, std::uint32_t> midpoints;  // by the edge's two vertices, lower first
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const std::uint64_t key = a < b ? std::uint64_t(a) << 32 | b : std::uint64_t(b) << 32 | a;
            const auto [it, added] = midpoints.try_emplace(key, static_cast<std::uint32_t>(p.positions.size()));
            if (added) p.positions.push_back(glm::normalize(p.positions[a] + p.positions[b]));
            return it->second;
        };
        std::vector<std::uint32_t> next;
        next.reserve(p.indices.size() * 4);
        for (std::size_t i = 0; i < p.indices.size(); i += 3) {
            const std::uint32_t a = p.indices[i], b = p.indices[i + 1], c = p.indices[i + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        p.indices = std::move(next);
    }
    p.normals = p.positions;
    p.closedOutward = true;
    return p;
}

Model sphereModel(int subdivisions) {
    Model m;
    m.name = "sphere " + std::to_string(20 << (2 * subdivisions));
    m.primitives.push_back(subdividedSphere(subdivisions));
    PhongMaterial white;
    white.specular = glm::dvec3(0.5);
    white.shininess = 32;
    white.doubleSided = false;  // closed
    m.materials.push_back(white);
    m.bounds = {{-1, -1, -1}, {1, 1, 1}};
    return m;
}

}  // namespace glserve
