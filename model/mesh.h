// The model: the paper's JSON mesh format, loaded and validated on the CPU; upload lives elsewhere.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

struct Vertex {
    glm::dvec3 position;  // model space
    glm::dvec3 normal;    // model space, any non-zero length (zero ones are repaired on load)
    glm::dvec2 texCoord;  // s, t; t = 0 at the bottom of the texture, as in GL
};

// Axis-aligned bounds of the model; the camera is fitted to their sphere.
struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    glm::dvec3 center() const { return (min + max) * 0.5; }
    double radius() const { return glm::length(max - min) * 0.5; }
};

struct Mesh {
    std::vector<Vertex> vertices;
    std::vector<std::uint16_t> indices;  // triangles, counter-clockwise seen from outside
    Bounds bounds;
    std::vector<std::string> warnings;   // what the loader repaired or noticed, for the log
    // 64-bit FNV-1a over the loaded positions, normals, texture coordinates
    // and indices (after repairs): two files that render alike hash alike.
    std::uint64_t contentHash = 0;
};

// The content hash of `mesh` as it is now (parseMesh stores it in Mesh::contentHash).
std::uint64_t meshContentHash(const Mesh& mesh);

// A mesh file that cannot be used; the message names the field and index.
struct MeshError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Parses and validates the paper's format: vertexPositions, vertexNormals,
// vertexTextureCoords, indices. Throws MeshError.
Mesh parseMesh(std::string_view json);
Mesh loadMeshFile(const std::string& path);

// The house of the paper, rebuilt (assets/house.json, built into the binary).
const Mesh& builtinHouse();

}  // namespace glserve
