// A loaded model as bytes and back: what a bake writes once, so that a start or a cold request reads it in milliseconds instead of building it again.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "model.h"

namespace glserve {

// Every field of `model` that drawing, the reference, the camera or the log
// reads (primitives with their LOD chains, normal maps, clusters and feature
// edges; materials; decoded textures; the surface BVH; bounds, hash, flags,
// warnings), in one fixed order, little-endian. Times and Model::info (the
// loader's steps, with their times) are left out, so the same model encodes
// to the same bytes on every run and machine of one build.
std::vector<std::uint8_t> encodeModel(const Model& model);

// Reads what encodeModel wrote. Every count is checked against the bytes left
// before anything is allocated, and every index against the array it names
// (vertices, materials, textures, BVH nodes, edge faces): a damaged payload
// throws ModelError naming `name` and what is wrong; it is never drawn.
Model decodeModel(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace glserve
