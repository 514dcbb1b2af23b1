// Whether back faces can show: closed, consistently wound surfaces, and which way round they are wound.
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

namespace glserve {

// A hash of a position's exact bits, for welding vertices by position.
std::uint64_t positionKey(const glm::vec3& v);

// Whether the triangles form closed surfaces, consistently wound: every
// edge (vertices welded by exact position, so texture seams do not open
// it) is met once in each direction.
bool isClosedSurface(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

// The volume the triangles enclose, signed by their winding: positive where
// they turn counter-clockwise seen from outside (their front faces outward),
// negative for the same surface wound inward. Summed in double about the
// bounding box's centre, so that a model far from the origin loses nothing.
double signedVolume(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

// Closed, consistently wound and every connected part wound outward (a
// positive signed volume of its own): seen from outside (the eye
// never enters a model) no back face can show, so culling them changes no
// pixel whatever the material says. A closed surface wound inward shows its
// back faces from outside and must be drawn two-sided.
bool isClosedOutward(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

}  // namespace glserve
