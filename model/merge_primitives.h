// Primitives that share a material joined into one draw, so that level of detail simplifies them together.
#pragma once

#include <cstddef>

namespace glserve {

struct Model;

// Joins every primitive with the same material, and the same attributes
// (texture coordinates, vertex colours, each present or not), into the first
// of them, in file order: one draw per material, and one index list the
// simplifier sees whole, so that a part too small for levels of its own is
// simplified with the rest of its material (a CAD model's many small parts).
// Vertices are not welded: where two parts meet, their borders stay locked
// as before. Returns how many primitives were joined into others; throws
// ModelError past 2^32 vertices in one (32-bit indices). Run before
// anything that is built per primitive (closedOutward, LOD, clusters, edges).
std::size_t mergeByMaterial(Model& model);

}  // namespace glserve
