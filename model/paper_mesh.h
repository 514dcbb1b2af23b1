// The paper's JSON mesh format (its house, or --mesh FILE), read into a Model like every other file.
#pragma once

#include <string>
#include <string_view>

#include "model.h"

namespace glserve {

// A mesh file that cannot be used; the message names the field and index.
struct MeshError : ModelError {
    using ModelError::ModelError;
};

// Parses and validates the paper's format (vertexPositions, vertexNormals,
// vertexTextureCoords, indices) into one primitive of one material: the
// paper's Phong coefficients (Material's defaults), its brick texture,
// double-sided (the house has no floor: its inside shows). Viewed, as in the
// paper, from distance 8 (Model::framed false); aa auto draws it with gpaa.
// No level of detail and no collision surface: the bounding sphere stops the
// eye, as it always has for the house. Zero normals are repaired and normals
// against their face's winding reported (Model::warnings). Throws MeshError.
Model parsePaperMesh(std::string_view json, const std::string& name, const ModelLimits& limits = {});
// The same from a file of at most limits.maxFileBytes.
Model loadPaperMesh(const std::string& path, const ModelLimits& limits = {});

// The house of the paper, rebuilt (assets/house.json, built into the binary).
const Model& builtinHouse();

}  // namespace glserve
