#include "model.h"
#include "merge_primitives.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "closed_surface.h"
#include "model_build.h"
#include "model_files.h"

namespace glserve {
namespace {

// FNV-1a, fed field by field (never a struct: padding would make equal models differ).
struct Fnv {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    void bytes(const void* data, std::size_t length) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < length; ++i) {
            hash ^= p[i];
            hash *= 0x100000001b3ull;
        }
    }
    template <class T>
    void value(const T& v) { bytes(&v, sizeof v); }
    template <class T>
    void array(const std::vector<T>& v) {
        value(static_cast<std::uint64_t>(v.size()));  // so that where one array ends is hashed too
        bytes(v.data(), v.size() * sizeof(T));
    }
};

static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::vec2) == 8, "packed float vectors");

std::uint64_t contentHash(const Model& model) {
    Fnv f;
    f.value(static_cast<std::uint64_t>(model.primitives.size()));
    for (const Primitive& p : model.primitives) {
        f.array(p.positions);
        f.array(p.normals);
        f.array(p.texCoords);
        f.array(p.indices);
        f.array(p.colors);
        f.value(p.material);
    }
    f.value(static_cast<std::uint64_t>(model.materials.size()));
    for (const PhongMaterial& m : model.materials) {
        for (const glm::dvec3* c : {&m.ambient, &m.diffuse, &m.specular}) {
            f.value(c->x);
            f.value(c->y);
            f.value(c->z);
        }
        f.value(m.shininess);
        f.value(m.baseTexture);
        f.value(static_cast<std::uint8_t>(m.builtinTexture));
        f.value(static_cast<std::uint8_t>(m.doubleSided));
        f.value(static_cast<std::uint8_t>(m.alpha));
        f.value(m.alphaCutoff);
        f.value(m.baseAlpha);
    }
    f.value(static_cast<std::uint64_t>(model.textures.size()));
    for (const ModelTexture& t : model.textures) {
        f.value(t.image.width);
        f.value(t.image.height);
        f.value(t.image.channels);
        for (int y = 0; y < t.image.height; ++y) f.bytes(t.image.row(y).data(), t.image.rowBytes());
    }
    return f.hash;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Sum of the un-normalized face normals (twice each face's area) at every
// vertex: big faces weigh more, slivers almost nothing.
std::vector<glm::dvec3> areaWeightedNormals(const Primitive& p) {
    std::vector<glm::dvec3> sum(p.positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const glm::dvec3 a(p.positions[p.indices[t]]), b(p.positions[p.indices[t + 1]]), c(p.positions[p.indices[t + 2]]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) sum[p.indices[t + k]] += n;
    }
    return sum;
}

glm::vec3 unitOr(const glm::dvec3& v, const glm::vec3& fallback) {
    const double length = glm::length(v);
    return length > 0.0 && std::isfinite(length) ? glm::vec3(v / length) : fallback;
}

}  // namespace

FeatureEdges featureEdges(const Primitive& primitive) {
    std::vector<std::span<const std::uint32_t>> levels = {primitive.indices};
    for (const LodLevel& lod : primitive.lods) levels.emplace_back(lod.indices);
    return FeatureEdges(primitive.positions, primitive.normals, primitive.texCoords, levels);
}

std::size_t Model::triangleCount() const {
    std::size_t n = 0;
    for (const Primitive& p : primitives) n += p.indices.size() / 3;
    return n;
}

std::size_t Model::vertexCount() const {
    std::size_t n = 0;
    for (const Primitive& p : primitives) n += p.positions.size();
    return n;
}

std::uint64_t Model::gpuBytes() const {
    std::uint64_t bytes = 0;
    for (const Primitive& p : primitives) {
        bytes += p.positions.size() * 32ull + p.indices.size() * 4ull + p.colors.size() * 12ull;
        for (const LodLevel& lod : p.lods) {
            bytes += lod.indices.size() * 4ull + lod.normals.size() * 12ull;
            // A normal-mapped level: its RGBA8 map and its own vertices (GpuModel's MappedVertex, 40 bytes).
            if (lod.normalMap)
                bytes += lod.normalMap->texels.size() * 4ull + lod.indices.size() * (40ull + (p.colors.empty() ? 0ull : 12ull));
        }
    }
    for (const ModelTexture& t : textures) bytes += detail::textureGpuBytes(t.image.width, t.image.height);
    return bytes;
}

namespace detail {

std::uint64_t textureGpuBytes(int width, int height) {
    std::uint64_t bytes = 0;
    std::uint64_t w = static_cast<std::uint64_t>(std::max(width, 1)), h = static_cast<std::uint64_t>(std::max(height, 1));
    for (;;) {
        bytes += w * h * 16;
        if (w == 1 && h == 1) break;
        w = std::max<std::uint64_t>(w / 2, 1);
        h = std::max<std::uint64_t>(h / 2, 1);
    }
    return bytes;
}

void finishModel(Model& model, const ModelLimits& limits) {
    const std::string& name = model.name;
    if (model.triangleCount() == 0) throw ModelError(name + ": no triangles to draw");
    if (model.primitives.size() > limits.maxPrimitives)
        throw ModelError(name + ": " + std::to_string(model.primitives.size()) + " primitives, over the limit of " +
                         std::to_string(limits.maxPrimitives));
    if (model.triangleCount() > limits.maxTriangles)
        throw ModelError(name + ": " + std::to_string(model.triangleCount()) + " triangles, over the limit of " +
                         std::to_string(limits.maxTriangles));
    if (model.materials.empty()) model.materials.push_back(PhongMaterial{.name = "default"});
    for (const PhongMaterial& m : model.materials) {
        const bool finiteColours = std::isfinite(m.ambient.x + m.ambient.y + m.ambient.z + m.diffuse.x + m.diffuse.y + m.diffuse.z +
                                                 m.specular.x + m.specular.y + m.specular.z);
        if (!finiteColours || !std::isfinite(m.shininess))  // the loaders check; this guards the shaders
            throw ModelError(name + ": material \"" + m.name + "\" has a coefficient that is not a finite number");
        if (!(m.alphaCutoff >= 0.0 && m.alphaCutoff <= 1.0) || !(m.baseAlpha >= 0.0 && m.baseAlpha <= 1.0))
            throw ModelError(name + ": material \"" + m.name + "\" has an alpha or alpha cutoff outside 0..1");
    }

    std::size_t computed = 0, repaired = 0, renormalized = 0;
    for (std::size_t i = 0; i < model.primitives.size(); ++i) {
        Primitive& p = model.primitives[i];
        const std::string where = name + ": primitive " + std::to_string(i);
        for (std::size_t v = 0; v < p.positions.size(); ++v)
            if (!finite(p.positions[v]) || glm::length(glm::dvec3(p.positions[v])) > 1e30)
                throw ModelError(where + ": position of vertex " + std::to_string(v) +
                                 " is not a finite number within 1e30");
        for (std::size_t v = 0; v < p.texCoords.size(); ++v)
            if (!std::isfinite(p.texCoords[v].x) || !std::isfinite(p.texCoords[v].y))
                throw ModelError(where + ": texture coordinate of vertex " + std::to_string(v) + " is not finite");
        if (!p.colors.empty() && p.colors.size() != p.positions.size())
            throw ModelError(where + ": " + std::to_string(p.colors.size()) + " colours for " + std::to_string(p.positions.size()) +
                             " vertices");
        for (std::size_t v = 0; v < p.colors.size(); ++v)
            if (!finite(p.colors[v])) throw ModelError(where + ": colour of vertex " + std::to_string(v) + " is not finite");
        for (std::uint32_t index : p.indices)
            if (index >= p.positions.size())  // the loaders check first; this guards the renderer
                throw ModelError(where + ": index " + std::to_string(index) + " is out of range");
        if (p.material >= model.materials.size())
            throw ModelError(where + ": material " + std::to_string(p.material) + " does not exist");

        if (p.normals.empty()) {
            const auto sum = areaWeightedNormals(p);
            p.normals.resize(p.positions.size());
            for (std::size_t v = 0; v < sum.size(); ++v) p.normals[v] = unitOr(sum[v], {0, 0, 1});
            ++computed;
            continue;
        }
        std::vector<glm::dvec3> sum;  // only when a normal needs it
        for (std::size_t v = 0; v < p.normals.size(); ++v) {
            glm::vec3& n = p.normals[v];
            const double length = finite(n) ? glm::length(glm::dvec3(n)) : 0.0;
            if (length > 1e-20 && std::isfinite(length)) {
                if (std::abs(length - 1.0) > 1e-3) ++renormalized;
                n = glm::vec3(glm::dvec3(n) / length);
                continue;
            }
            if (sum.empty()) sum = areaWeightedNormals(p);
            n = unitOr(sum[v], {0, 0, 1});
            ++repaired;
        }
    }
    if (computed)
        model.warnings.push_back(name + ": " + std::to_string(computed) +
                                 " primitive(s) without normals; computed area-weighted from their faces");
    if (repaired)
        model.warnings.push_back(name + ": " + std::to_string(repaired) +
                                 " normal(s) zero or not finite; replaced by their faces' area-weighted normal");
    if (renormalized)
        model.warnings.push_back(name + ": " + std::to_string(renormalized) + " normal(s) not of unit length; normalized");

    bool first = true;
    for (const Primitive& p : model.primitives)
        for (const glm::vec3& v : p.positions) {
            const glm::dvec3 d(v);
            if (first) model.bounds = {d, d};
            model.bounds.min = glm::min(model.bounds.min, d);
            model.bounds.max = glm::max(model.bounds.max, d);
            first = false;
        }
    if (!(model.bounds.radius() > 0.0)) throw ModelError(name + ": every vertex is at one point; nothing to see");
    if (model.gpuBytes() > limits.maxGpuBytes)
        throw ModelError(name + ": needs " + std::to_string(model.gpuBytes()) + " bytes of GPU memory, over the limit of " +
                         std::to_string(limits.maxGpuBytes));
    model.contentHash = contentHash(model);
}

void LoadBudget::charge(std::uint64_t bytes, const std::string& what) {
    if (bytes > left())
        throw ModelError(what + " needs " + std::to_string(bytes) + " bytes of GPU memory on top of the " + std::to_string(used_) +
                         " before it, over the limit of " + std::to_string(limit_) + " (max-gpu-bytes)");
    used_ += bytes;
}

ModelTexture decodeTexture(std::span<const std::uint8_t> bytes, const std::string& source,
                           const ModelLoadOptions& options, LoadBudget& budget) {
    ModelTexture texture{source, {}};
    try {
        // textureGpuBytes is at most 16 * 4/3 bytes a texel.
        texture.image = options.decodeImage(bytes, ImageLimits{options.limits.maxTextureSide, budget.left() * 3 / 64});
    } catch (const std::exception& e) {
        throw ModelError("texture " + source + " cannot be decoded: " + e.what());
    }
    Image& image = texture.image;
    if (image.width <= 0 || image.height <= 0 || image.width > options.limits.maxTextureSide ||
        image.height > options.limits.maxTextureSide)
        throw ModelError("texture " + source + " is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         ", outside 1.." + std::to_string(options.limits.maxTextureSide) + " a side");
    if (image.pixels.size() != image.rowBytes() * static_cast<std::size_t>(image.height))
        throw ModelError("texture " + source + ": the decoder returned a short image");
    budget.charge(textureGpuBytes(image.width, image.height), "texture " + source);
    // The picture's top row is t = 1 in GL: store bottom-up, as makeTexture does.
    Image flipped(image.width, image.height, image.channels);
    for (int y = 0; y < image.height; ++y)
        std::memcpy(flipped.row(y).data(), image.row(image.height - 1 - y).data(), image.rowBytes());
    image = std::move(flipped);
    return texture;
}

}  // namespace detail

Model loadModel(const std::string& path, const ModelLoadOptions& options) {
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of('/');
    std::string extension = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot + 1);
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
    const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
    if (extension != "gltf" && extension != "glb" && extension != "obj" && extension != "stl" && extension != "ply" &&
        extension != "3ds")
        throw ModelError(path + ": not a model file (.gltf, .glb, .obj, .stl, .ply or .3ds)");
    const std::vector<std::uint8_t> bytes = readModelFile(path, options.limits.maxFileBytes);
    Model model = extension == "obj"   ? parseObj(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                                                  folder, path, options)
                  : extension == "stl" ? parseStl(bytes, path, options)
                  : extension == "ply" ? parsePly(bytes, path, options)
                  : extension == "3ds" ? parse3ds(bytes, folder, path, options)
                                       : parseGltf(bytes, folder, path, options);
    const std::size_t drawsBefore = model.primitives.size();
    if (const std::size_t joined = mergeByMaterial(model); joined > 0)
        model.info.push_back(std::to_string(drawsBefore) + " primitives joined into " + std::to_string(model.primitives.size()) +
                             " by material (one draw and one simplification each)");
    for (Primitive& p : model.primitives) p.closedOutward = isClosedOutward(p.positions, p.indices);
    if (options.buildLod) {
        model.lodBuild = buildLodChains(model, options.lod);
        if (model.lodBuild.budgetExhausted)
            model.warnings.push_back("level of detail: the " + std::to_string(static_cast<long long>(options.lod.budgetMs)) +
                                     " ms build budget ran out; some primitives draw at full detail only");
        if (model.lodBuild.normalMapsSkipped)
            model.warnings.push_back("level of detail: the build budget ran out before every normal map was baked; "
                                     "those levels draw with their vertex normals");
    }
    // After the LOD build, whose clusters may reorder level 0: the surface names triangles in the final order.
    model.surface = SurfaceBvh::build(model);
    const auto edgesStart = std::chrono::steady_clock::now();
    for (Primitive& p : model.primitives) {
        p.edges = std::make_shared<const FeatureEdges>(featureEdges(p));
        model.edgeBuild.edges += p.edges->edgeCount();
    }
    model.edgeBuild.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - edgesStart).count();
    return model;
}

}  // namespace glserve
