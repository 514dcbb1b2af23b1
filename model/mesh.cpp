#include "mesh.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "embedded_assets.h"

namespace glserve {
namespace {

using nlohmann::json;

constexpr std::string_view kKnownFields[] = {"vertexPositions", "vertexNormals", "vertexTextureCoords", "indices"};

std::string at(std::string_view field, std::size_t index) {
    return std::string(field) + "[" + std::to_string(index) + "]";
}

const json& requireArray(const json& root, std::string_view field) {
    auto it = root.find(field);
    if (it == root.end()) throw MeshError("mesh: missing field \"" + std::string(field) + "\"");
    if (!it->is_array()) throw MeshError("mesh: \"" + std::string(field) + "\" must be an array of numbers");
    return *it;
}

std::vector<double> readNumbers(const json& root, std::string_view field, std::size_t perVertex,
                                std::string_view what) {
    const json& array = requireArray(root, field);
    if (array.empty()) throw MeshError("mesh: \"" + std::string(field) + "\" is empty");
    if (array.size() % perVertex != 0)
        throw MeshError("mesh: " + std::string(field) + " has " + std::to_string(array.size()) +
                        " numbers, not a multiple of " + std::to_string(perVertex) + " (" + std::string(what) +
                        " per vertex); the array is damaged, as in the paper's printed copy");
    std::vector<double> out;
    out.reserve(array.size());
    for (std::size_t i = 0; i < array.size(); ++i) {
        if (!array[i].is_number()) throw MeshError("mesh: " + at(field, i) + " is not a number");
        const double v = array[i].get<double>();
        if (!std::isfinite(v) || std::abs(v) > 1e30) throw MeshError("mesh: " + at(field, i) + " is not a finite number within 1e30");
        out.push_back(v);
    }
    return out;
}

std::vector<std::uint16_t> readIndices(const json& root, std::size_t vertexCount) {
    const json& array = requireArray(root, "indices");
    if (array.empty()) throw MeshError("mesh: \"indices\" is empty");
    if (array.size() % 3 != 0)
        throw MeshError("mesh: indices has " + std::to_string(array.size()) +
                        " entries, not a multiple of 3 (one triangle is three indices)");
    std::vector<std::uint16_t> out;
    out.reserve(array.size());
    for (std::size_t i = 0; i < array.size(); ++i) {
        if (!array[i].is_number_integer() && !array[i].is_number_unsigned())
            throw MeshError("mesh: " + at("indices", i) + " is not an integer");
        const auto v = array[i].get<long long>();
        if (v < 0 || static_cast<std::size_t>(v) >= vertexCount)
            throw MeshError("mesh: " + at("indices", i) + " = " + std::to_string(v) + " is out of range (" +
                            std::to_string(vertexCount) + " vertices)");
        out.push_back(static_cast<std::uint16_t>(v));
    }
    return out;
}

glm::dvec3 faceNormal(const Mesh& mesh, std::size_t triangle) {
    const auto& a = mesh.vertices[mesh.indices[3 * triangle]].position;
    const auto& b = mesh.vertices[mesh.indices[3 * triangle + 1]].position;
    const auto& c = mesh.vertices[mesh.indices[3 * triangle + 2]].position;
    return glm::cross(b - a, c - a);  // length = twice the area; direction from the winding
}

std::string triangleName(const Mesh& mesh, std::size_t t) {
    return "triangle " + std::to_string(t) + " (vertices " + std::to_string(mesh.indices[3 * t]) + ", " +
           std::to_string(mesh.indices[3 * t + 1]) + ", " + std::to_string(mesh.indices[3 * t + 2]) + ")";
}

void rejectDegenerateTriangles(const Mesh& mesh) {
    const double scale = glm::length(mesh.bounds.max - mesh.bounds.min);
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
        // Relative to the model's size, so the test means the same at 1e-3 and 1e20.
        const double area2 = glm::length(faceNormal(mesh, t) / scale / scale);
        if (!(area2 > 1e-12))
            throw MeshError("mesh: " + triangleName(mesh, t) + " is degenerate (zero area); check vertexPositions");
    }
}

// A zero normal would reach the shader as a NaN; give it the mean of its
// faces' normals instead and say so.
void repairZeroNormals(Mesh& mesh) {
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        if (glm::length(mesh.vertices[v].normal) > 0.0) continue;
        glm::dvec3 sum(0.0);
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t)
            for (int k = 0; k < 3; ++k)
                if (mesh.indices[3 * t + k] == v) sum += glm::normalize(faceNormal(mesh, t));
        mesh.vertices[v].normal = glm::length(sum) > 0.0 ? glm::normalize(sum) : glm::dvec3(0, 0, 1);
        mesh.warnings.push_back("vertexNormals of vertex " + std::to_string(v) +
                                " is zero; replaced by the normal of its faces");
    }
}

void reportFlippedNormals(Mesh& mesh) {
    for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
        const glm::dvec3 face = faceNormal(mesh, t);
        for (int k = 0; k < 3; ++k) {
            const std::uint16_t v = mesh.indices[3 * t + k];
            if (glm::dot(face, mesh.vertices[v].normal) < 0.0)
                mesh.warnings.push_back(triangleName(mesh, t) + ": the normal of vertex " + std::to_string(v) +
                                        " points against the face's winding (flipped normal or winding)");
        }
    }
}

Bounds computeBounds(const std::vector<Vertex>& vertices) {
    Bounds b{vertices.front().position, vertices.front().position};
    for (const auto& v : vertices) {
        b.min = glm::min(b.min, v.position);
        b.max = glm::max(b.max, v.position);
    }
    return b;
}

}  // namespace

std::uint64_t meshContentHash(const Mesh& mesh) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    auto bytes = [&hash](const void* data, std::size_t length) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < length; ++i) {
            hash ^= p[i];
            hash *= 0x100000001b3ull;
        }
    };
    // Field by field, not the struct: padding bytes would make equal meshes differ.
    for (const Vertex& v : mesh.vertices) {
        for (double c : {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z, v.texCoord.x, v.texCoord.y})
            bytes(&c, sizeof c);
    }
    const std::uint64_t count = mesh.indices.size();
    bytes(&count, sizeof count);  // so that where the vertices end is part of the hash
    bytes(mesh.indices.data(), mesh.indices.size() * sizeof mesh.indices[0]);
    return hash;
}

Mesh parseMesh(std::string_view text) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400
        throw MeshError(std::string("mesh: not valid JSON: ") + e.what());
    }
    if (!root.is_object()) throw MeshError("mesh: the file must be a JSON object");

    Mesh mesh;
    for (const auto& [key, value] : root.items()) {
        bool known = false;
        for (auto k : kKnownFields) known = known || key == k;
        if (!known) mesh.warnings.push_back("mesh: field \"" + key + "\" is not part of the format; ignored");
    }

    const auto positions = readNumbers(root, "vertexPositions", 3, "x, y, z");
    const auto normals = readNumbers(root, "vertexNormals", 3, "x, y, z");
    const auto texCoords = readNumbers(root, "vertexTextureCoords", 2, "s, t");
    const std::size_t count = positions.size() / 3;
    if (normals.size() / 3 != count)
        throw MeshError("mesh: vertexNormals describes " + std::to_string(normals.size() / 3) +
                        " vertices but vertexPositions " + std::to_string(count));
    if (texCoords.size() / 2 != count)
        throw MeshError("mesh: vertexTextureCoords describes " + std::to_string(texCoords.size() / 2) +
                        " vertices but vertexPositions " + std::to_string(count));
    if (count > 65536) throw MeshError("mesh: more than 65536 vertices; 16-bit indices cannot reach them");

    mesh.vertices.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        mesh.vertices[i] = {{positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]},
                            {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]},
                            {texCoords[2 * i], texCoords[2 * i + 1]}};
    }
    mesh.indices = readIndices(root, count);
    mesh.bounds = computeBounds(mesh.vertices);
    rejectDegenerateTriangles(mesh);
    repairZeroNormals(mesh);
    reportFlippedNormals(mesh);
    mesh.contentHash = meshContentHash(mesh);
    return mesh;
}

Mesh loadMeshFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MeshError("mesh: cannot open " + path);
    std::ostringstream text;
    text << in.rdbuf();
    return parseMesh(text.str());
}

const Mesh& builtinHouse() {
    static const Mesh house = parseMesh(assets::house_json);
    return house;
}

}  // namespace glserve
