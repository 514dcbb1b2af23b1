// What the glTF and OBJ loaders share once they have primitives: normals, checks, bounds, hash, limits.
#pragma once

#include <span>
#include <string>

#include "model.h"

namespace glserve::detail {

// Completes a loaded model, or throws ModelError prefixed with model.name:
// refuses a model without triangles, non-finite positions or texture
// coordinates, and one past limits.maxTriangles or maxGpuBytes; computes
// area-weighted normals where a primitive has none (said once), replaces zero
// or non-finite normals by them and normalizes the rest (said once, with the
// count); then the bounds and the content hash.
void finishModel(Model& model, const ModelLimits& limits);

// The GPU bytes of an image's float mip chain (16 bytes a texel, every level).
std::uint64_t textureGpuBytes(int width, int height);

// Decodes one texture with options.decodeImage and stores it in GL's row
// order; adds its GPU bytes to `textureBytes` and refuses it past
// limits.maxGpuBytes, so that many textures cannot add up before
// finishModel looks. ModelError (without the model's name) on failure.
ModelTexture decodeTexture(std::span<const std::uint8_t> bytes, const std::string& source,
                           const ModelLoadOptions& options, std::uint64_t& textureBytes);

}  // namespace glserve::detail
