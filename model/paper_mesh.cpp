#include "paper_mesh.h"

#include <cmath>
#include <memory>

#include <nlohmann/json.hpp>

#include "closed_surface.h"
#include "embedded_assets.h"
#include "model_build.h"
#include "model_files.h"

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

std::vector<std::uint32_t> readIndices(const json& root, std::size_t vertexCount) {
    const json& array = requireArray(root, "indices");
    if (array.empty()) throw MeshError("mesh: \"indices\" is empty");
    if (array.size() % 3 != 0)
        throw MeshError("mesh: indices has " + std::to_string(array.size()) +
                        " entries, not a multiple of 3 (one triangle is three indices)");
    std::vector<std::uint32_t> out;
    out.reserve(array.size());
    for (std::size_t i = 0; i < array.size(); ++i) {
        if (!array[i].is_number_integer() && !array[i].is_number_unsigned())
            throw MeshError("mesh: " + at("indices", i) + " is not an integer");
        const auto v = array[i].get<long long>();
        if (v < 0 || static_cast<unsigned long long>(v) >= vertexCount)
            throw MeshError("mesh: " + at("indices", i) + " = " + std::to_string(v) + " is out of range (" +
                            std::to_string(vertexCount) + " vertices)");
        out.push_back(static_cast<std::uint32_t>(v));
    }
    return out;
}

glm::dvec3 faceNormal(const Primitive& p, std::size_t triangle) {
    const glm::dvec3 a(p.positions[p.indices[3 * triangle]]);
    const glm::dvec3 b(p.positions[p.indices[3 * triangle + 1]]);
    const glm::dvec3 c(p.positions[p.indices[3 * triangle + 2]]);
    return glm::cross(b - a, c - a);  // length = twice the area; direction from the winding
}

std::string triangleName(const Primitive& p, std::size_t t) {
    return "triangle " + std::to_string(t) + " (vertices " + std::to_string(p.indices[3 * t]) + ", " +
           std::to_string(p.indices[3 * t + 1]) + ", " + std::to_string(p.indices[3 * t + 2]) + ")";
}

void rejectDegenerateTriangles(const Primitive& p) {
    glm::dvec3 low(p.positions.front()), high(low);
    for (const glm::vec3& v : p.positions) {
        low = glm::min(low, glm::dvec3(v));
        high = glm::max(high, glm::dvec3(v));
    }
    const double scale = glm::length(high - low);
    for (std::size_t t = 0; t < p.indices.size() / 3; ++t) {
        // Relative to the model's size, so the test means the same at 1e-3 and 1e20.
        const double area2 = glm::length(faceNormal(p, t) / scale / scale);
        if (!(area2 > 1e-12))
            throw MeshError("mesh: " + triangleName(p, t) + " is degenerate (zero area); check vertexPositions");
    }
}

// A zero normal would reach the shader as a NaN; give it the mean of its
// faces' normals instead and say so, vertex by vertex (the format's files are small).
void repairZeroNormals(Primitive& p, std::vector<std::string>& warnings) {
    std::vector<glm::dvec3> sum;  // of unit face normals, by vertex: only when a normal needs it
    for (std::size_t v = 0; v < p.normals.size(); ++v) {
        if (glm::length(glm::dvec3(p.normals[v])) > 0.0) continue;
        if (sum.empty()) {
            sum.assign(p.positions.size(), glm::dvec3(0.0));
            for (std::size_t t = 0; t < p.indices.size() / 3; ++t)
                for (int k = 0; k < 3; ++k) sum[p.indices[3 * t + k]] += glm::normalize(faceNormal(p, t));
        }
        p.normals[v] = glm::length(sum[v]) > 0.0 ? glm::vec3(glm::normalize(sum[v])) : glm::vec3(0, 0, 1);
        warnings.push_back("vertexNormals of vertex " + std::to_string(v) + " is zero; replaced by the normal of its faces");
    }
}

void reportFlippedNormals(const Primitive& p, std::vector<std::string>& warnings) {
    for (std::size_t t = 0; t < p.indices.size() / 3; ++t) {
        const glm::dvec3 face = faceNormal(p, t);
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = p.indices[3 * t + k];
            if (glm::dot(face, glm::dvec3(p.normals[v])) < 0.0)
                warnings.push_back(triangleName(p, t) + ": the normal of vertex " + std::to_string(v) +
                                   " points against the face's winding (flipped normal or winding)");
        }
    }
}

// The paper's own coefficients (Material's defaults) and brick, on both sides.
PhongMaterial paperMaterial() {
    const Material paper;
    PhongMaterial m;
    m.name = "paper";
    m.ambient = paper.ambient;
    m.diffuse = paper.diffuse;
    m.specular = paper.specular;
    m.shininess = paper.shininess;
    m.builtinTexture = TextureName::Brick;
    m.doubleSided = true;
    return m;
}

}  // namespace

Model parsePaperMesh(std::string_view text, const std::string& name, const ModelLimits& limits) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400
        throw MeshError(std::string("mesh: not valid JSON: ") + e.what());
    }
    if (!root.is_object()) throw MeshError("mesh: the file must be a JSON object");

    Model model;
    model.name = name;
    for (const auto& [key, value] : root.items()) {
        bool known = false;
        for (auto k : kKnownFields) known = known || key == k;
        if (!known) model.warnings.push_back("mesh: field \"" + key + "\" is not part of the format; ignored");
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

    Primitive& p = model.primitives.emplace_back();
    p.positions.resize(count);
    p.normals.resize(count);
    p.texCoords.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        p.positions[i] = glm::vec3(glm::dvec3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]));
        p.normals[i] = glm::vec3(glm::dvec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]));
        p.texCoords[i] = glm::vec2(glm::dvec2(texCoords[2 * i], texCoords[2 * i + 1]));
    }
    p.indices = readIndices(root, count);
    rejectDegenerateTriangles(p);
    repairZeroNormals(p, model.warnings);
    reportFlippedNormals(p, model.warnings);
    model.materials.push_back(paperMaterial());
    model.framed = false;
    model.autoGpaa = true;
    try {
        detail::finishModel(model, limits);
    } catch (const MeshError&) {
        throw;
    } catch (const ModelError& e) {
        throw MeshError(e.what());
    }
    p.closedOutward = isClosedOutward(p.positions, p.indices);
    p.edges = std::make_shared<const FeatureEdges>(featureEdges(p));
    model.edgeBuild.edges = p.edges->edgeCount();
    return model;
}

Model loadPaperMesh(const std::string& path, const ModelLimits& limits) {
    std::vector<std::uint8_t> bytes;
    try {
        bytes = readModelFile(path, limits.maxFileBytes);
    } catch (const ModelError& e) {
        throw MeshError(std::string("mesh: ") + e.what());
    }
    return parsePaperMesh(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path, limits);
}

const Model& builtinHouse() {
    static const Model house = parsePaperMesh(assets::house_json, "house");
    return house;
}

}  // namespace glserve
