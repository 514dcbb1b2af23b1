// glTF 2.0 (.gltf with its files, .glb, data URIs) into a Model. tinygltf parses the JSON; every
// index, size and number it hands back is checked here before use, so its types stop in this file.
//
// [SECTION] file access: tinygltf's callbacks, confined to the model's folder
// [SECTION] container checks done before tinygltf sees the bytes (GLB chunks, JSON depth)
// [SECTION] accessors: bounds, types, reading
// [SECTION] materials and textures
// [SECTION] the node tree, flattened
// [SECTION] parseGltf
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "gltf_header.h"
#include "gltf_meshopt.h"
#include "model.h"
#include "model_build.h"
#include "model_files.h"

namespace glserve {
namespace {

// ---------------------------------------------------------------- [SECTION] file access

// tinygltf joins its base directory and a uri before asking for a file; this
// marker as the base lets our callbacks tell the model's files from the "./"
// (the process's working directory) that tinygltf also tries.
constexpr std::string_view kBase = "\x01model-folder";

struct FileAccess {
    const ModelFolder* folder;
    std::uint64_t maxBytes;  // for every file the model names, together: a thousand buffers naming one file read it a thousand times
    std::uint64_t read = 0;
    std::string failure;  // the first refusal, reported by parseGltf even where tinygltf only warns
};

std::string_view relativeName(const std::string& path) {
    std::string_view p(path);
    if (p.size() <= kBase.size() + 1 || p.substr(0, kBase.size()) != kBase || p[kBase.size()] != '/') return {};
    return p.substr(kBase.size() + 1);
}

bool fileExists(const std::string& path, void*) { return !relativeName(path).empty(); }

std::string expandFilePath(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    try {
        *out = readWithin(*access.folder, relativeName(path), access.maxBytes, access.read, "file");
        return true;
    } catch (const ModelError& e) {
        if (access.failure.empty()) access.failure = e.what();
        if (err) *err += std::string(e.what()) + "\n";
        return false;
    }
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not allowed\n";
    return false;
}

// Keeps an image's encoded bytes for decoding later, and only if a material
// uses it. Images in a bufferView are left for imageBytes(), which checks the
// view against its buffer (tinygltf hands over the view unchecked).
bool keepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                    int size, void*) {
    image->as_is = true;
    if (image->bufferView < 0 && bytes && size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

// ---------------------------------------------------------------- [SECTION] container checks

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// Checks the GLB header and chunk table and returns the length tinygltf may
// see. (tinygltf 2.7 forgets the 8-byte chunk header when it bounds the BIN
// chunk, so a chunk length up to 8 past the end would be read.)
std::size_t checkGlb(std::span<const std::uint8_t> b, const std::string& name) {
    auto fail = [&](const std::string& what) { return ModelError(name + ": not a valid GLB file: " + what); };
    if (b.size() < 20) throw fail("shorter than its 12-byte header and one chunk header");
    if (std::memcmp(b.data(), "glTF", 4) != 0) throw fail("no \"glTF\" magic");
    if (le32(b.data() + 4) != 2) throw fail("version " + std::to_string(le32(b.data() + 4)) + ", not 2");
    const std::uint64_t length = le32(b.data() + 8);
    if (length > b.size()) throw fail("the header says " + std::to_string(length) + " bytes, the file has " + std::to_string(b.size()));
    if (length < 20) throw fail("the header's length is under 20 bytes");
    const std::uint64_t jsonLength = le32(b.data() + 12);
    if (le32(b.data() + 16) != 0x4E4F534Au) throw fail("the first chunk is not JSON");
    if (jsonLength == 0 || 20 + jsonLength > length) throw fail("the JSON chunk's length runs past the file");
    const std::uint64_t binHeader = 20 + jsonLength;
    if (binHeader < length) {
        if (binHeader + 8 > length) throw fail("a chunk header is cut off after the JSON chunk");
        const std::uint64_t binLength = le32(b.data() + binHeader);
        if (le32(b.data() + binHeader + 4) != 0x004E4942u) throw fail("the second chunk is not BIN");
        if (binHeader + 8 + binLength > length) throw fail("the BIN chunk's length runs past the file");
    }
    return static_cast<std::size_t>(length);
}

// The GLB `b` (checked) with its JSON chunk replaced by `json`, its BIN chunk as it was.
std::vector<std::uint8_t> repackGlb(std::span<const std::uint8_t> b, const std::string& json) {
    const std::size_t oldJsonEnd = 20 + le32(b.data() + 12);
    const std::size_t padded = (json.size() + 3) / 4 * 4;
    const std::size_t rest = b.size() - oldJsonEnd;
    std::vector<std::uint8_t> out(20 + padded + rest, ' ');
    const auto put32 = [&](std::size_t at, std::uint64_t v) {
        for (int i = 0; i < 4; ++i) out[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
    };
    std::memcpy(out.data(), b.data(), 8);  // magic and version
    put32(8, out.size());
    put32(12, padded);
    put32(16, 0x4E4F534Au);
    std::memcpy(out.data() + 20, json.data(), json.size());
    if (rest > 0) std::memcpy(out.data() + 20 + padded, b.data() + oldJsonEnd, rest);
    return out;
}

// tinygltf copies "extras" and "extensions" into its own tree recursively:
// bound the nesting before it does, so that "[[[[..." cannot exhaust the stack.
void checkJsonDepth(std::string_view text, const std::string& name) {
    constexpr int kMaxDepth = 64;
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxDepth)
                throw ModelError(name + ": JSON nested deeper than " + std::to_string(kMaxDepth) + " levels at byte " +
                                 std::to_string(i));
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

// Refuses, with the reason that applies, a glTF 1.0 file and one that requires
// an extension glserve does not read; returns a line for each required one it
// may ignore (the picture stays right without it, or is as near as the rule says).
std::vector<std::string> checkHeader(const detail::GltfHeader& h, const std::string& name) {
    if (!h.parsed) return {};  // tinygltf's parse error says what is wrong
    if (h.version == "1" || h.version == "1.0" || h.version.rfind("1.", 0) == 0)
        throw ModelError(name + ": glTF 1.0 is not supported; convert it to glTF 2.0 (gltf-pipeline does)");
    std::vector<std::string> ignored;
    std::string unsupported;
    for (const std::string& e : h.extensionsRequired) {
        if (e == "KHR_lights_punctual")
            ignored.push_back("its lights (KHR_lights_punctual) are ignored: glserve lights every model with the request's light");
        else if (e == "KHR_materials_emissive_strength")
            ignored.push_back("emission (KHR_materials_emissive_strength) is ignored, as all emission is");
        else if (e == "KHR_texture_transform")
            continue;  // applied to the base colour texture's coordinates at load
        else if (e == "KHR_draco_mesh_compression")
            throw ModelError(name + ": its meshes are Draco-compressed (KHR_draco_mesh_compression), which glserve does not "
                                    "decode; export it without Draco");
        else if (e == "KHR_mesh_quantization")
            continue;  // read: integer attributes (readComponent)
        else if (e == "EXT_meshopt_compression")
            continue;  // decoded after loading (gltf_meshopt.h)
        else if (e == "KHR_texture_basisu")
            throw ModelError(name + ": its textures are KTX2/Basis Universal (KHR_texture_basisu), which glserve cannot decode; "
                                    "export PNG or JPEG textures");
        else
            unsupported += (unsupported.empty() ? "" : ", ") + e;
    }
    if (!unsupported.empty()) throw ModelError(name + ": requires extensions glserve does not support: " + unsupported);
    return ignored;
}

std::optional<glm::dmat3> textureTransform(const tinygltf::ExtensionMap& extensions);

// ---------------------------------------------------------------- [SECTION] accessors

int componentBytes(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;
    }
}

// A checked window onto one accessor's elements.
struct AccessorView {
    const std::uint8_t* data = nullptr;  // the first element
    std::size_t stride = 0;
    std::size_t count = 0;
    int componentType = 0;
    bool normalized = false;

    const std::uint8_t* element(std::size_t i) const { return data + i * stride; }
};

class GltfReader {
public:
    GltfReader(const tinygltf::Model& gltf, std::string name) : gltf_(gltf), name_(std::move(name)) {}

    ModelError error(const std::string& what) const { return ModelError(name_ + ": " + what); }

    // The accessor `index` for `role` ("POSITION of mesh 0 primitive 1"),
    // checked: it exists, has one of `types` of `components` components, is
    // not sparse, and every byte of every element lies inside its buffer view
    // and the view inside its buffer.
    AccessorView accessor(int index, const std::string& role, int components, std::initializer_list<int> types) const {
        if (index < 0 || static_cast<std::size_t>(index) >= gltf_.accessors.size())
            throw error(role + ": accessor " + std::to_string(index) + " does not exist (" +
                        std::to_string(gltf_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = gltf_.accessors[static_cast<std::size_t>(index)];
        const std::string where = "accessor " + std::to_string(index) + " (" + role + ")";
        if (a.sparse.isSparse) throw error(where + ": sparse accessors are not supported");
        if (componentCount(a.type) != components)
            throw error(where + ": type has " + std::to_string(componentCount(a.type)) + " components, " +
                        std::to_string(components) + " expected");
        if (std::find(types.begin(), types.end(), a.componentType) == types.end())
            throw error(where + ": componentType " + std::to_string(a.componentType) + " is not allowed here");
        if (a.count == 0) throw error(where + ": count is 0");
        if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= gltf_.bufferViews.size())
            throw error(where + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
        const tinygltf::BufferView& v = gltf_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        const std::string viewName = "bufferView " + std::to_string(a.bufferView);
        const std::span<const std::uint8_t> view = viewBytes(a.bufferView);
        const std::size_t elementBytes = static_cast<std::size_t>(componentBytes(a.componentType)) * components;
        const std::size_t stride = v.byteStride == 0 ? elementBytes : v.byteStride;
        if (v.byteStride != 0 && (v.byteStride < elementBytes || v.byteStride > 252))
            throw error(where + ": " + viewName + " has byteStride " + std::to_string(v.byteStride) + ", outside " +
                        std::to_string(elementBytes) + "..252");
        // count <= view bytes (each element is at least one byte), so the products below cannot overflow.
        if (a.byteOffset > view.size() || a.count > view.size() ||
            (a.count - 1) * stride + elementBytes > view.size() - a.byteOffset)
            throw error(where + ": " + std::to_string(a.count) + " elements from byteOffset " +
                        std::to_string(a.byteOffset) + " run past the end of " + viewName + " (" +
                        std::to_string(view.size()) + " bytes)");
        return {view.data() + a.byteOffset, stride, a.count, a.componentType, a.normalized};
    }

    // The bytes of a buffer view, checked against its buffer.
    std::span<const std::uint8_t> viewBytes(int index) const {
        if (index < 0 || static_cast<std::size_t>(index) >= gltf_.bufferViews.size())
            throw error("bufferView " + std::to_string(index) + " does not exist");
        const tinygltf::BufferView& v = gltf_.bufferViews[static_cast<std::size_t>(index)];
        const std::string viewName = "bufferView " + std::to_string(index);
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= gltf_.buffers.size())
            throw error(viewName + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const std::vector<unsigned char>& buffer = gltf_.buffers[static_cast<std::size_t>(v.buffer)].data;
        if (v.byteOffset > buffer.size() || v.byteLength > buffer.size() - v.byteOffset)
            throw error(viewName + ": bytes " + std::to_string(v.byteOffset) + ".." +
                        std::to_string(v.byteOffset + v.byteLength) + " run past the end of buffer " +
                        std::to_string(v.buffer) + " (" + std::to_string(buffer.size()) + " bytes)");
        return {buffer.data() + v.byteOffset, v.byteLength};
    }

    const tinygltf::Model& gltf() const { return gltf_; }
    const std::string& name() const { return name_; }

private:
    const tinygltf::Model& gltf_;
    std::string name_;
};

float readFloat(const std::uint8_t* p) {
    float f;
    std::memcpy(&f, p, 4);
    return f;
}

// A component of an accessor as glTF defines it: a float as it is; an integer
// normalized to [0, 1] (unsigned) or [-1, 1] (signed, max(c / 127, -1)), or
// as its value where the accessor is not normalized (KHR_mesh_quantization).
float readComponent(const AccessorView& a, std::size_t element, int component) {
    const std::uint8_t* p = a.element(element) + component * componentBytes(a.componentType);
    const auto scaled = [&](double value, double max, bool isSigned) {
        if (!a.normalized) return static_cast<float>(value);
        return static_cast<float>(isSigned ? std::max(value / max, -1.0) : value / max);
    };
    switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return scaled(static_cast<std::int8_t>(*p), 127.0, true);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return scaled(*p, 255.0, false);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return scaled(v, 32767.0, true);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return scaled(v, 65535.0, false);
        }
        default: return readFloat(p);
    }
}

std::uint32_t readIndex(const AccessorView& a, std::size_t element) {
    const std::uint8_t* p = a.element(element);
    switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        default: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
}

// ---------------------------------------------------------------- [SECTION] materials and textures

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

bool allFinite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The rule of model.h: metallic-roughness onto Phong.
PhongMaterial phongFromGltf(const tinygltf::Material& m, const GltfReader& reader, std::size_t index) {
    const auto& pbr = m.pbrMetallicRoughness;
    const std::string where = "material " + std::to_string(index);
    if (pbr.baseColorFactor.size() != 4 || !allFinite(pbr.baseColorFactor))
        throw reader.error(where + ": baseColorFactor must be four finite numbers");
    if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
        throw reader.error(where + ": metallicFactor and roughnessFactor must be finite");
    const glm::dvec3 base(clamp01(pbr.baseColorFactor[0]), clamp01(pbr.baseColorFactor[1]),
                          clamp01(pbr.baseColorFactor[2]));
    const double r = clamp01(pbr.roughnessFactor), metal = clamp01(pbr.metallicFactor);
    PhongMaterial out;
    out.name = m.name.empty() ? where : m.name;
    out.ambient = base;
    out.diffuse = base;
    out.specular = glm::dvec3((1.0 - r) * (0.5 + 0.5 * metal));
    out.shininess = std::min((2.0 / std::max(r * r * r * r, 1e-4) - 2.0) / 4.0, 10000.0);
    out.doubleSided = m.doubleSided;
    out.baseAlpha = clamp01(pbr.baseColorFactor[3]);
    if (m.alphaMode == "MASK") out.alpha = PhongMaterial::Alpha::Mask;
    else if (m.alphaMode == "BLEND") out.alpha = PhongMaterial::Alpha::Blend;
    else if (m.alphaMode != "OPAQUE")
        throw reader.error(where + ": alphaMode \"" + m.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    if (!std::isfinite(m.alphaCutoff) || m.alphaCutoff < 0.0)
        throw reader.error(where + ": alphaCutoff must be a finite number at least 0");
    out.alphaCutoff = std::min(m.alphaCutoff, 1.0);
    return out;
}

class TextureTable {
public:
    TextureTable(const GltfReader& reader, const ModelLoadOptions& options, Model& model, detail::LoadBudget& budget)
        : reader_(reader), options_(options), model_(model), budget_(budget) {}

    // The Model texture for glTF texture `index`, decoded on first use; -1 without a decoder.
    int texture(int index, const std::string& where) {
        const auto& gltf = reader_.gltf();
        if (index < 0 || static_cast<std::size_t>(index) >= gltf.textures.size())
            throw reader_.error(where + ": texture " + std::to_string(index) + " does not exist");
        const int source = gltf.textures[static_cast<std::size_t>(index)].source;
        if (source < 0 || static_cast<std::size_t>(source) >= gltf.images.size())
            throw reader_.error(where + ": texture " + std::to_string(index) + " has no image (source " +
                                std::to_string(source) + ")");
        if (auto it = decoded_.find(source); it != decoded_.end()) return it->second;
        if (!options_.decodeImage) {
            model_.warnings.push_back(reader_.name() + ": no image decoder; textures dropped, drawn untextured");
            return decoded_[source] = -1;
        }
        const tinygltf::Image& image = gltf.images[static_cast<std::size_t>(source)];
        const std::string shown = image.bufferView >= 0
                                      ? "image " + std::to_string(source) + " (bufferView " + std::to_string(image.bufferView) + ")"
                                      : "image " + std::to_string(source) +
                                            (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? " (data uri)" : " \"" + image.uri + "\"");
        std::span<const std::uint8_t> bytes = image.bufferView >= 0 ? reader_.viewBytes(image.bufferView)
                                                                    : std::span<const std::uint8_t>(image.image);
        if (bytes.empty()) throw reader_.error(shown + " has no data");
        try {
            model_.textures.push_back(detail::decodeTexture(bytes, shown, options_, budget_));
        } catch (const ModelError& e) {
            throw reader_.error(e.what());
        }
        return decoded_[source] = static_cast<int>(model_.textures.size() - 1);
    }

private:
    const GltfReader& reader_;
    const ModelLoadOptions& options_;
    Model& model_;
    std::map<int, int> decoded_;
    detail::LoadBudget& budget_;
};

// ---------------------------------------------------------------- [SECTION] the node tree, flattened

glm::dmat4 localTransform(const tinygltf::Node& node, const GltfReader& reader, int index) {
    const std::string where = "node " + std::to_string(index);
    auto need = [&](const std::vector<double>& v, std::size_t n, const char* field) {
        if (!v.empty() && (v.size() != n || !allFinite(v)))
            throw reader.error(where + ": " + field + " must be " + std::to_string(n) + " finite numbers");
        return !v.empty();
    };
    if (need(node.matrix, 16, "matrix")) {
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[static_cast<std::size_t>(c * 4 + r)];  // column-major, as glTF
        return m;
    }
    glm::dmat4 m(1.0);
    if (need(node.translation, 3, "translation"))
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (need(node.rotation, 4, "rotation")) {
        glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // glTF: x, y, z, w
        const double length = glm::length(q);
        if (!(length > 0.0)) throw reader.error(where + ": rotation is a zero quaternion");
        m = m * glm::mat4_cast(q / length);
    }
    if (need(node.scale, 3, "scale")) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

// The nodes to start from: the scene's roots, after checking that the nodes
// form trees (each node has at most one parent and roots have none), so the
// walk below visits each node once and cannot loop.
std::vector<int> sceneRoots(const GltfReader& reader, Model& model) {
    const auto& gltf = reader.gltf();
    const std::size_t n = gltf.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i)
        for (int child : gltf.nodes[i].children) {
            if (child < 0 || static_cast<std::size_t>(child) >= n)
                throw reader.error("node " + std::to_string(i) + ": child " + std::to_string(child) + " does not exist (" +
                                   std::to_string(n) + " nodes)");
            const auto c = static_cast<std::size_t>(child);
            if (parent[c] != -1 || c == i)
                throw reader.error("node " + std::to_string(child) + " has two parents (nodes " + std::to_string(parent[c]) +
                                   " and " + std::to_string(i) + "): glTF's nodes must form trees");
            parent[c] = static_cast<int>(i);
        }
    std::vector<int> roots;
    if (gltf.scenes.empty()) {
        if (n == 0) throw reader.error("no scenes and no nodes: nothing to draw");
        for (std::size_t i = 0; i < n; ++i)
            if (parent[i] == -1) roots.push_back(static_cast<int>(i));
        model.warnings.push_back(reader.name() + ": no scene; drawing every node without a parent");
    } else {
        int scene = gltf.defaultScene;
        if (scene < 0) scene = 0;
        if (static_cast<std::size_t>(scene) >= gltf.scenes.size())
            throw reader.error("scene " + std::to_string(scene) + " does not exist (" +
                               std::to_string(gltf.scenes.size()) + " scenes)");
        roots = gltf.scenes[static_cast<std::size_t>(scene)].nodes;
        if (roots.empty()) throw reader.error("scene " + std::to_string(scene) + " has no nodes: nothing to draw");
        std::set<int> seen;
        for (int root : roots) {
            if (root < 0 || static_cast<std::size_t>(root) >= n)
                throw reader.error("scene " + std::to_string(scene) + ": node " + std::to_string(root) + " does not exist");
            if (parent[static_cast<std::size_t>(root)] != -1)
                throw reader.error("scene " + std::to_string(scene) + " lists node " + std::to_string(root) +
                                   " as a root, but it is a child of node " +
                                   std::to_string(parent[static_cast<std::size_t>(root)]) + " (a cycle or a shared node)");
            if (!seen.insert(root).second)
                throw reader.error("scene " + std::to_string(scene) + " lists node " + std::to_string(root) + " twice");
        }
    }
    if (roots.empty()) throw reader.error("every node has a parent (the node graph is a cycle): nothing to draw");
    return roots;
}

class Flattener {
public:
    Flattener(const GltfReader& reader, const ModelLoadOptions& options, Model& model)
        : reader_(reader), options_(options), model_(model), budget_(options.limits.maxGpuBytes), textures_(reader, options, model, budget_) {}

    void run() {
        const auto& gltf = reader_.gltf();
        materialIndex_.assign(gltf.materials.size(), -1);
        struct Visit {
            int node;
            int depth;
            glm::dmat4 parent;
        };
        std::vector<Visit> stack;
        for (int root : sceneRoots(reader_, model_)) stack.push_back({root, 1, glm::dmat4(1.0)});
        while (!stack.empty()) {
            const Visit visit = stack.back();
            stack.pop_back();
            if (visit.depth > options_.limits.maxNodeDepth)
                throw reader_.error("node " + std::to_string(visit.node) + " is nested " + std::to_string(visit.depth) +
                                    " deep, over the limit of " + std::to_string(options_.limits.maxNodeDepth));
            const tinygltf::Node& node = gltf.nodes[static_cast<std::size_t>(visit.node)];
            const glm::dmat4 world = visit.parent * localTransform(node, reader_, visit.node);
            if (node.mesh >= 0) addMesh(node.mesh, world, visit.node);
            if (node.skin >= 0) ignored_.insert("skins");
            if (node.camera >= 0) ignored_.insert("cameras");
            if (!node.weights.empty()) ignored_.insert("morph target weights");
            for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
                stack.push_back({*it, visit.depth + 1, world});
        }
        if (!gltf.animations.empty()) ignored_.insert("animations");
        if (!gltf.lights.empty()) ignored_.insert("lights");
        if (!ignored_.empty()) {
            std::string list;
            for (const auto& what : ignored_) list += (list.empty() ? "" : ", ") + what;
            model_.warnings.push_back(reader_.name() + ": ignored (glserve draws static Phong triangles): " + list);
        }
        if (model_.primitives.empty()) {
            std::string why = "no triangles to draw";
            if (!skipped_.empty()) why += " (skipped: " + skipped_ + ")";
            throw reader_.error(why);
        }
        if (!skipped_.empty()) model_.warnings.push_back(reader_.name() + ": skipped " + skipped_);
    }

private:
    void addMesh(int meshIndex, const glm::dmat4& world, int nodeIndex) {
        const auto& gltf = reader_.gltf();
        if (static_cast<std::size_t>(meshIndex) >= gltf.meshes.size())
            throw reader_.error("node " + std::to_string(nodeIndex) + ": mesh " + std::to_string(meshIndex) +
                                " does not exist (" + std::to_string(gltf.meshes.size()) + " meshes)");
        const tinygltf::Mesh& mesh = gltf.meshes[static_cast<std::size_t>(meshIndex)];
        if (mesh.primitives.empty())  // tinygltf drops a "primitives" that is not an array
            skipped_ += (skipped_.empty() ? "" : "; ") + std::string("mesh ") + std::to_string(meshIndex) +
                        ": no primitives (\"primitives\" missing or not an array)";
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
            addPrimitive(mesh.primitives[p], "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(p), world);
    }

    void addPrimitive(const tinygltf::Primitive& prim, const std::string& where, const glm::dmat4& world) {
        static constexpr const char* kModes[] = {"points", "lines", "line loop", "line strip", "triangles",
                                                 "triangle strip", "triangle fan"};
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES) {
            const std::string modeName = mode <= 6 ? kModes[mode] : "unknown";
            skipped_ += (skipped_.empty() ? "" : "; ") + where + ": mode " + std::to_string(mode) + " (" + modeName +
                        "), only triangle lists are drawn";
            return;
        }
        if (!prim.targets.empty()) ignored_.insert("morph targets");
        for (const auto& [attribute, accessor] : prim.attributes)
            if (attribute != "POSITION" && attribute != "NORMAL" && attribute != "TEXCOORD_0")
                ignored_.insert("attribute " + attribute.substr(0, attribute.find('_')));

        const auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) throw reader_.error(where + ": no POSITION attribute");
        // KHR_mesh_quantization allows integer positions, normals and texture
        // coordinates (gltfpack writes them by default); without it only floats.
        const bool quantized = std::find(reader_.gltf().extensionsUsed.begin(), reader_.gltf().extensionsUsed.end(),
                                         "KHR_mesh_quantization") != reader_.gltf().extensionsUsed.end();
        const std::initializer_list<int> floatOnly = {TINYGLTF_COMPONENT_TYPE_FLOAT};
        const std::initializer_list<int> anyComponent = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
        const std::initializer_list<int> signedComponent = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                                            TINYGLTF_COMPONENT_TYPE_SHORT};
        const AccessorView positions =
            reader_.accessor(position->second, "POSITION of " + where, 3, quantized ? anyComponent : floatOnly);
        const std::size_t count = positions.count;

        Primitive out;
        std::size_t triangles = count / 3;
        AccessorView indices;
        if (prim.indices >= 0) {
            indices = reader_.accessor(prim.indices, "indices of " + where, 1,
                                       {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            if (indices.count % 3 != 0)
                throw reader_.error("accessor " + std::to_string(prim.indices) + " (indices of " + where + "): count " +
                                    std::to_string(indices.count) + " is not a multiple of 3");
            triangles = indices.count / 3;
        } else if (count % 3 != 0) {
            throw reader_.error(where + ": " + std::to_string(count) + " vertices without indices, not a multiple of 3");
        }
        // Running counts, not Model::triangleCount(): a file may instance millions of primitives.
        if (triangles_ + triangles > options_.limits.maxTriangles)
            throw reader_.error("over the limit of " + std::to_string(options_.limits.maxTriangles) +
                                " triangles (at " + where + ")");
        if (model_.primitives.size() + 1 > options_.limits.maxPrimitives)
            throw reader_.error("over the limit of " + std::to_string(options_.limits.maxPrimitives) +
                                " primitives (at " + where + ")");
        triangles_ += triangles;
        // From the counts, before a vertex is copied: a mesh instanced by a
        // thousand nodes is a thousand copies (Model::gpuBytes' 32 bytes a
        // vertex, 4 an index).
        try {
            budget_.charge(std::uint64_t(count) * 32 + std::uint64_t(triangles) * 12, where);
        } catch (const ModelError& e) {
            throw reader_.error(e.what());
        }

        const glm::dmat3 linear(world);
        const double det = glm::determinant(linear);
        out.positions.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            const glm::dvec3 p(readComponent(positions, i, 0), readComponent(positions, i, 1), readComponent(positions, i, 2));
            out.positions[i] = glm::vec3(world * glm::dvec4(p, 1.0));
        }
        if (const auto normal = prim.attributes.find("NORMAL"); normal != prim.attributes.end()) {
            const AccessorView normals =
                reader_.accessor(normal->second, "NORMAL of " + where, 3, quantized ? signedComponent : floatOnly);
            if (normals.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normals.normalized)
                throw reader_.error("accessor " + std::to_string(normal->second) + " (NORMAL of " + where +
                                    "): integer normals must be normalized");
            if (normals.count != count)
                throw reader_.error(where + ": NORMAL has " + std::to_string(normals.count) + " elements, POSITION " +
                                    std::to_string(count));
            // Normals go through the inverse transpose; a singular transform
            // leaves them zero, and finishModel takes the faces' normals.
            const glm::dmat3 normalMatrix = det != 0.0 ? glm::inverseTranspose(linear) : glm::dmat3(0.0);
            out.normals.resize(count);
            for (std::size_t i = 0; i < count; ++i) {
                const glm::dvec3 n(readComponent(normals, i, 0), readComponent(normals, i, 1), readComponent(normals, i, 2));
                out.normals[i] = glm::vec3(normalMatrix * n);
            }
        }
        if (const auto uv = prim.attributes.find("TEXCOORD_0"); uv != prim.attributes.end()) {
            const AccessorView uvs =
                reader_.accessor(uv->second, "TEXCOORD_0 of " + where, 2,
                                 quantized ? anyComponent
                                           : std::initializer_list<int>{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            if (!quantized && uvs.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !uvs.normalized)
                throw reader_.error("accessor " + std::to_string(uv->second) + " (TEXCOORD_0 of " + where +
                                    "): integer texture coordinates must be normalized");
            if (uvs.count != count)
                throw reader_.error(where + ": TEXCOORD_0 has " + std::to_string(uvs.count) + " elements, POSITION " +
                                    std::to_string(count));
            out.texCoords.resize(count);
            // glTF's v runs down the picture from its top row; GL's t runs up from its bottom row.
            for (std::size_t i = 0; i < count; ++i)
                out.texCoords[i] = {readComponent(uvs, i, 0), 1.0f - readComponent(uvs, i, 1)};
        }

        out.indices.resize(triangles * 3);
        for (std::size_t i = 0; i < out.indices.size(); ++i) {
            const std::uint32_t index = prim.indices >= 0 ? readIndex(indices, i) : static_cast<std::uint32_t>(i);
            if (index >= count)
                throw reader_.error("accessor " + std::to_string(prim.indices) + " (indices of " + where + "): element " +
                                    std::to_string(i) + " is " + std::to_string(index) + ", out of range (" +
                                    std::to_string(count) + " vertices)");
            out.indices[i] = index;
        }
        // A mirroring transform turns counter-clockwise faces clockwise: swap two corners back.
        if (det < 0.0)
            for (std::size_t t = 0; t < out.indices.size(); t += 3) std::swap(out.indices[t + 1], out.indices[t + 2]);
        out.material = material(prim.material, where);
        if (prim.material >= 0 && !out.texCoords.empty())
            if (const auto t = transforms_.find(prim.material); t != transforms_.end())
                for (glm::vec2& uv : out.texCoords) {
                    // In glTF's uv (v down), then back to GL's t.
                    const glm::dvec3 moved = t->second * glm::dvec3(uv.x, 1.0 - double(uv.y), 1.0);
                    uv = glm::vec2(glm::dvec2(moved.x, 1.0 - moved.y));
                }
        const PhongMaterial& m = model_.materials[out.material];
        if (m.baseTexture >= 0 && out.texCoords.empty())
            model_.warnings.push_back(reader_.name() + ": " + where + " has a textured material but no TEXCOORD_0; drawn untextured");
        model_.primitives.push_back(std::move(out));
    }

    std::uint32_t material(int index, const std::string& where) {
        const auto& gltf = reader_.gltf();
        if (index < 0) {
            if (defaultMaterial_ < 0) {
                model_.materials.push_back(PhongMaterial{.name = "default"});
                defaultMaterial_ = static_cast<int>(model_.materials.size() - 1);
            }
            return static_cast<std::uint32_t>(defaultMaterial_);
        }
        if (static_cast<std::size_t>(index) >= gltf.materials.size())
            throw reader_.error(where + ": material " + std::to_string(index) + " does not exist (" +
                                std::to_string(gltf.materials.size()) + " materials)");
        int& mapped = materialIndex_[static_cast<std::size_t>(index)];
        if (mapped < 0) {
            const tinygltf::Material& m = gltf.materials[static_cast<std::size_t>(index)];
            PhongMaterial phong = phongFromGltf(m, reader_, static_cast<std::size_t>(index));
            const auto& base = m.pbrMetallicRoughness.baseColorTexture;
            if (base.index >= 0) {
                phong.baseTexture = textures_.texture(base.index, "material " + std::to_string(index));
                if (base.texCoord != 0) ignored_.insert("texture coordinate sets other than TEXCOORD_0");
                if (const auto t = textureTransform(base.extensions)) transforms_[index] = *t;
            }
            if (m.normalTexture.index >= 0) ignored_.insert("normal textures");
            if (m.occlusionTexture.index >= 0) ignored_.insert("occlusion textures");
            if (m.emissiveTexture.index >= 0 || (m.emissiveFactor.size() == 3 && allFinite(m.emissiveFactor) &&
                                                 (m.emissiveFactor[0] > 0 || m.emissiveFactor[1] > 0 || m.emissiveFactor[2] > 0)))
                ignored_.insert("emission");
            if (phong.alpha == PhongMaterial::Alpha::Blend && blended_++ == 0)
                model_.warnings.push_back(reader_.name() + ": material \"" + phong.name +
                                          "\" has alphaMode BLEND, drawn as MASK at 0.5, as is any other BLEND "
                                          "material (glserve neither sorts nor blends)");
            if (m.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0) ignored_.insert("metallic-roughness textures");
            model_.materials.push_back(std::move(phong));
            mapped = static_cast<int>(model_.materials.size() - 1);
        }
        return static_cast<std::uint32_t>(mapped);
    }

    const GltfReader& reader_;
    const ModelLoadOptions& options_;
    Model& model_;
    detail::LoadBudget budget_;  // vertices and indices of every instance, and textures, before they are allocated
    TextureTable textures_;
    std::vector<int> materialIndex_;  // glTF material -> Model material, -1 until used
    std::map<int, glm::dmat3> transforms_;  // glTF material -> its base texture's KHR_texture_transform
    int defaultMaterial_ = -1;
    std::size_t triangles_ = 0;      // so far, over every instance
    std::set<std::string> ignored_;   // said once each, in one warning
    std::size_t blended_ = 0;         // BLEND materials: the first is said
    std::string skipped_;             // primitives not drawn, and why
};

// KHR_texture_transform on a texture reference, as its specification's matrix
// (offset + rotation * scale, in glTF's uv, v down); nullopt without one.
// Numbers that are not finite are refused by the caller's checks of the result.
std::optional<glm::dmat3> textureTransform(const tinygltf::ExtensionMap& extensions) {
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end() || !it->second.IsObject()) return std::nullopt;
    const tinygltf::Value& t = it->second;
    const auto pair = [&](const char* key, glm::dvec2 fallback) {
        if (!t.Has(key)) return fallback;
        const tinygltf::Value& v = t.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber()) return fallback;
        return glm::dvec2(v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble());
    };
    const glm::dvec2 offset = pair("offset", glm::dvec2(0.0)), scale = pair("scale", glm::dvec2(1.0));
    const double r = t.Has("rotation") && t.Get("rotation").IsNumber() ? t.Get("rotation").GetNumberAsDouble() : 0.0;
    // Columns, as the specification's GLSL writes them.
    const glm::dmat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::dmat3 rotation(std::cos(r), std::sin(r), 0, -std::sin(r), std::cos(r), 0, 0, 0, 1);
    const glm::dmat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return translation * rotation * scaling;
}

std::string firstLine(const std::string& text) {
    const std::size_t start = text.find_first_not_of(" \n");
    if (start == std::string::npos) return "";
    return text.substr(start, text.find('\n', start) - start);
}

}  // namespace

// ---------------------------------------------------------------- [SECTION] parseGltf

Model parseGltf(std::span<const std::uint8_t> bytes, const std::string& folder, const std::string& name,
                const ModelLoadOptions& options) {
    if (bytes.size() > options.limits.maxFileBytes)
        throw ModelError(name + ": " + std::to_string(bytes.size()) + " bytes, over the limit of " +
                         std::to_string(options.limits.maxFileBytes) + " bytes");
    // A .gltf may be a GLB in disguise and the other way round: trust the magic, not the name.
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::size_t length = bytes.size();
    std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (binary) {
        length = checkGlb(bytes, name);
        json = json.substr(20, le32(bytes.data() + 12));
    }
    checkJsonDepth(json, name);
    const detail::GltfHeader header = detail::readGltfHeader(json);
    const std::vector<std::string> ignoredExtensions = checkHeader(header, name);
    std::vector<std::uint8_t> repacked;  // a GLB whose JSON names fallback buffers, with the loadable JSON
    if (header.loadableJson) {
        json = *header.loadableJson;
        if (binary) {
            repacked = repackGlb(bytes.subspan(0, length), *header.loadableJson);
            bytes = repacked;
            length = repacked.size();
        }
    }

    const ModelFolder modelFolder(folder, options.root, &options.fileRead);
    FileAccess access{&modelFolder, options.limits.maxFileBytes, 0, {}};
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &access});
    loader.SetImageLoader(&keepImageBytes, nullptr);
    tinygltf::Model gltf;
    std::string err, warn;
    bool ok = false;
    try {
        const std::string base(kBase);
        ok = binary ? loader.LoadBinaryFromMemory(&gltf, &err, &warn, bytes.data(), static_cast<unsigned>(length), base)
                    : loader.LoadASCIIFromString(&gltf, &err, &warn, json.data(), static_cast<unsigned>(json.size()), base);
    } catch (const std::exception& e) {  // nlohmann's, or std::vector::at inside tinygltf
        throw ModelError(name + ": not valid glTF: " + e.what());
    }
    if (!access.failure.empty()) throw ModelError(name + ": " + access.failure);
    if (!ok) {
        const std::string why = firstLine(err);
        throw ModelError(name + ": not valid glTF: " + (why.empty() ? "tinygltf refused it" : why));
    }

    Model model;
    model.name = name;
    if (gltf.asset.version.rfind("2.", 0) != 0)
        throw ModelError(name + ": asset.version is \"" + gltf.asset.version + "\"; only glTF 2.0 is read");
    detail::decodeMeshoptViews(gltf, header.fallbackBuffers, options.limits.maxFileBytes, name);
    for (const std::string& e : ignoredExtensions) model.warnings.push_back(name + ": " + e);
    if (const std::string w = firstLine(warn); !w.empty()) model.warnings.push_back(name + ": tinygltf: " + w);
    const GltfReader reader(gltf, name);
    Flattener(reader, options, model).run();
    detail::finishModel(model, options.limits);
    return model;
}

}  // namespace glserve
