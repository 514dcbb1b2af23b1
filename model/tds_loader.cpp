// 3D Studio (.3ds) into a Model: a strict walk of the chunk tree (each chunk's length checked
// against its parent's end), the mesh objects with their faces, texture coordinates, smoothing
// groups and materials, and each mesh's local matrix where it mirrors the object.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model.h"
#include "model_build.h"
#include "model_files.h"

namespace glserve {
namespace {

// The chunk ids this loader reads (3D Studio's own numbers).
enum : std::uint16_t {
    kMain = 0x4D4D,
    kEditor = 0x3D3D,
    kObject = 0x4000,
    kTriangleMesh = 0x4100,
    kVertices = 0x4110,
    kFaces = 0x4120,
    kFaceMaterial = 0x4130,
    kTexCoords = 0x4140,
    kSmoothing = 0x4150,
    kLocalMatrix = 0x4160,
    kLight = 0x4600,
    kCamera = 0x4700,
    kMaterial = 0xAFFF,
    kMaterialName = 0xA000,
    kAmbient = 0xA010,
    kDiffuse = 0xA020,
    kSpecular = 0xA030,
    kShininess = 0xA040,
    kShininessStrength = 0xA041,
    kTextureMap = 0xA200,
    kMapFile = 0xA300,
    kKeyframer = 0xB000,
    kColorFloat = 0x0010,
    kColorBytes = 0x0011,
    kColorBytesGamma = 0x0012,
    kColorFloatGamma = 0x0013,
    kPercentInt = 0x0030,
    kPercentFloat = 0x0031,
};

// A chunk's data: bytes [begin, end) of the file, and where it starts, for messages.
struct Chunk {
    std::uint16_t id = 0;
    std::size_t begin = 0, end = 0;  // of the data, after the 6-byte header
};

class Reader {
public:
    Reader(std::span<const std::uint8_t> bytes, const std::string& name) : bytes_(bytes), name_(name) {}

    [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
        throw ModelError(name_ + ": at byte " + std::to_string(offset) + ": " + what);
    }

    // The chunks directly inside [begin, end), each checked to lie within it.
    std::vector<Chunk> children(std::size_t begin, std::size_t end) const {
        std::vector<Chunk> out;
        for (std::size_t at = begin; at < end;) {
            if (end - at < 6) fail(at, std::to_string(end - at) + " bytes left in the parent chunk, fewer than a chunk header's 6");
            const std::uint16_t id = u16(at);
            const std::uint32_t length = u32(at + 2);
            if (length < 6 || length > end - at)
                fail(at, "chunk 0x" + hex(id) + " claims " + std::to_string(length) + " bytes; its parent has " +
                             std::to_string(end - at) + " left");
            out.push_back({id, at + 6, at + length});
            at += length;
        }
        return out;
    }

    std::uint16_t u16(std::size_t at) const {
        need(at, 2);
        return static_cast<std::uint16_t>(bytes_[at] | bytes_[at + 1] << 8);
    }
    std::uint32_t u32(std::size_t at) const {
        need(at, 4);
        return std::uint32_t(bytes_[at]) | std::uint32_t(bytes_[at + 1]) << 8 | std::uint32_t(bytes_[at + 2]) << 16 |
               std::uint32_t(bytes_[at + 3]) << 24;
    }
    float f32(std::size_t at) const {
        const std::uint32_t bits = u32(at);
        float v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    std::uint8_t u8(std::size_t at) const {
        need(at, 1);
        return bytes_[at];
    }
    // A NUL-terminated name inside [at, end): the name and the offset past its NUL.
    std::pair<std::string, std::size_t> name(std::size_t at, std::size_t end) const {
        const std::size_t limit = std::min(end, at + 256);
        for (std::size_t i = at; i < limit; ++i)
            if (bytes_[i] == 0) return {std::string(reinterpret_cast<const char*>(bytes_.data()) + at, i - at), i + 1};
        fail(at, "a name with no terminating NUL within 256 bytes of its chunk");
    }
    // Fails unless `count` records of `size` bytes fit in [at, end).
    void fits(std::size_t at, std::size_t end, std::uint64_t count, std::size_t size, const char* what) const {
        if (at > end || count * size > end - at)
            fail(at, std::string(what) + ": " + std::to_string(count) + " of " + std::to_string(size) + " bytes each, but the chunk holds " +
                         std::to_string(at > end ? 0 : end - at));
    }
    static std::string hex(std::uint16_t id) {
        char out[8];
        std::snprintf(out, sizeof out, "%04X", id);
        return out;
    }

private:
    void need(std::size_t at, std::size_t n) const {
        if (at > bytes_.size() || n > bytes_.size() - at) fail(at, "the file ends inside a chunk");
    }
    std::span<const std::uint8_t> bytes_;
    const std::string& name_;
};

struct Face {
    std::array<std::uint16_t, 3> v;
    std::uint32_t smoothing = 0;
    int material = -1;  // index into the model's materials, -1: the default one
};

struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> texCoords;
    std::vector<Face> faces;
    std::optional<glm::dmat3> local;  // the mesh's coordinate system (0x4160), its 3x3 part
    bool smoothingGroups = false;     // the file gives them (0x4150); else normals follow the crease angle
};

struct MaterialSpec {
    PhongMaterial phong;
    std::string map;          // the diffuse map's file name, as written
    double shininess = 0.0;   // 0..1 (3D Studio's percentage)
    double strength = 1.0;    // 0..1: the highlight's strength
};

class TdsLoader {
public:
    TdsLoader(std::span<const std::uint8_t> bytes, const std::string& folder, const std::string& name,
              const ModelLoadOptions& options)
        : r_(bytes, name), bytes_(bytes), folder_(folder), name_(name), options_(options), budget_(options.limits.maxGpuBytes) {}

    Model load() {
        if (bytes_.size() < 6 || r_.u16(0) != kMain) r_.fail(0, "not a 3D Studio file (no main chunk 0x4D4D)");
        const std::uint32_t length = r_.u32(2);
        if (length < 6 || length > bytes_.size())
            r_.fail(0, "the main chunk claims " + std::to_string(length) + " bytes; the file has " + std::to_string(bytes_.size()));
        // Some exporters pad the file past the main chunk: what follows it is not read.
        if (length < bytes_.size())
            model_.warnings.push_back(name_ + ": " + std::to_string(bytes_.size() - length) + " bytes after the main chunk ignored");
        for (const Chunk& c : r_.children(6, length)) {
            if (c.id == kEditor) editor(c);
            else if (c.id == kKeyframer) keyframer_ = true;
        }
        return finish();
    }

private:
    void editor(const Chunk& editorChunk) {
        // Materials first, wherever they stand: faces name them.
        const std::vector<Chunk> chunks = r_.children(editorChunk.begin, editorChunk.end);
        for (const Chunk& c : chunks)
            if (c.id == kMaterial) material(c);
        for (const Chunk& c : chunks)
            if (c.id == kObject) object(c);
    }

    glm::dvec3 color(const Chunk& parent) {
        std::optional<glm::dvec3> linear, gamma;
        for (const Chunk& c : r_.children(parent.begin, parent.end)) {
            if (c.id == kColorFloat || c.id == kColorFloatGamma) {
                r_.fits(c.begin, c.end, 3, 4, "a colour");
                glm::dvec3 v(r_.f32(c.begin), r_.f32(c.begin + 4), r_.f32(c.begin + 8));
                for (int k = 0; k < 3; ++k) v[k] = std::isfinite(v[k]) ? std::clamp(v[k], 0.0, 1.0) : 0.0;  // clamp keeps a NaN
                (c.id == kColorFloat ? linear : gamma) = v;
            } else if (c.id == kColorBytes || c.id == kColorBytesGamma) {
                r_.fits(c.begin, c.end, 3, 1, "a colour");
                const glm::dvec3 v(r_.u8(c.begin) / 255.0, r_.u8(c.begin + 1) / 255.0, r_.u8(c.begin + 2) / 255.0);
                (c.id == kColorBytes ? linear : gamma) = v;
            }
        }
        // 3D Studio writes the colour twice, plain and gamma-corrected; the plain one is what it shows.
        if (linear) return *linear;
        if (gamma) return *gamma;
        r_.fail(parent.begin, "a colour chunk with no colour in it");
    }

    double percent(const Chunk& parent) {
        for (const Chunk& c : r_.children(parent.begin, parent.end)) {
            if (c.id == kPercentInt) {
                r_.fits(c.begin, c.end, 1, 2, "a percentage");
                return std::clamp(static_cast<std::int16_t>(r_.u16(c.begin)) / 100.0, 0.0, 1.0);
            }
            if (c.id == kPercentFloat) {
                r_.fits(c.begin, c.end, 1, 4, "a percentage");
                const float v = r_.f32(c.begin);
                return std::isfinite(v) ? std::clamp(v / 100.0, 0.0, 1.0) : 0.0;
            }
        }
        r_.fail(parent.begin, "a percentage chunk with no percentage in it");
    }

    void material(const Chunk& m) {
        if (materials_.size() >= options_.limits.maxPrimitives)
            r_.fail(m.begin, "more than " + std::to_string(options_.limits.maxPrimitives) + " materials, the limit of primitives");
        MaterialSpec spec;
        spec.phong.specular = glm::dvec3(0.0);
        std::string materialName;
        for (const Chunk& c : r_.children(m.begin, m.end)) {
            switch (c.id) {
                case kMaterialName: materialName = r_.name(c.begin, c.end).first; break;
                case kAmbient: spec.phong.ambient = color(c); break;
                case kDiffuse: spec.phong.diffuse = color(c); break;
                case kSpecular: spec.phong.specular = color(c); break;
                case kShininess: spec.shininess = percent(c); break;
                case kShininessStrength: spec.strength = percent(c); break;
                case kTextureMap:
                    for (const Chunk& t : r_.children(c.begin, c.end))
                        if (t.id == kMapFile) spec.map = r_.name(t.begin, t.end).first;
                    break;
                default: break;
            }
        }
        // The rule, for the renderer and the reference alike: the highlight's
        // colour times its strength; 3D Studio's shininess percentage onto the
        // exponent 0..128, GL's fixed-function range that its viewers used.
        spec.phong.specular *= spec.strength;
        spec.phong.shininess = spec.shininess * 128.0;
        spec.phong.name = materialName.empty() ? "material " + std::to_string(materials_.size()) : materialName;
        materialIndex_[materialName] = static_cast<int>(materials_.size());
        materials_.push_back(std::move(spec));
    }

    void object(const Chunk& o) {
        const auto [objectName, rest] = r_.name(o.begin, o.end);
        for (const Chunk& c : r_.children(rest, o.end)) {
            if (c.id == kTriangleMesh) mesh(objectName, c);
            else if (c.id == kCamera) ++cameras_;
            else if (c.id == kLight) ++lights_;
        }
    }

    void mesh(const std::string& objectName, const Chunk& m) {
        if (meshes_.size() >= options_.limits.maxPrimitives)
            r_.fail(m.begin, "more than " + std::to_string(options_.limits.maxPrimitives) + " mesh objects, the limit of primitives");
        Mesh out;
        out.name = objectName;
        for (const Chunk& c : r_.children(m.begin, m.end)) {
            switch (c.id) {
                case kVertices: {
                    r_.fits(c.begin, c.end, 1, 2, "a vertex count");
                    const std::uint16_t n = r_.u16(c.begin);
                    r_.fits(c.begin + 2, c.end, n, 12, "vertices");
                    charge(n * 32ull, "vertices of " + objectName);
                    out.positions.resize(n);
                    for (std::size_t i = 0; i < n; ++i) {
                        const std::size_t at = c.begin + 2 + 12 * i;
                        out.positions[i] = {r_.f32(at), r_.f32(at + 4), r_.f32(at + 8)};
                    }
                    break;
                }
                case kTexCoords: {
                    r_.fits(c.begin, c.end, 1, 2, "a texture coordinate count");
                    const std::uint16_t n = r_.u16(c.begin);
                    r_.fits(c.begin + 2, c.end, n, 8, "texture coordinates");
                    out.texCoords.resize(n);
                    for (std::size_t i = 0; i < n; ++i) out.texCoords[i] = {r_.f32(c.begin + 2 + 8 * i), r_.f32(c.begin + 6 + 8 * i)};
                    break;
                }
                case kLocalMatrix: {
                    r_.fits(c.begin, c.end, 12, 4, "a local matrix");
                    glm::dmat3 axes;
                    for (int col = 0; col < 3; ++col)
                        for (int row = 0; row < 3; ++row) axes[col][row] = r_.f32(c.begin + 4 * std::size_t(3 * col + row));
                    out.local = axes;
                    break;
                }
                case kFaces: faces(c, out); break;
                default: break;
            }
        }
        if (!out.texCoords.empty() && out.texCoords.size() != out.positions.size())
            r_.fail(m.begin, "object \"" + objectName + "\" has " + std::to_string(out.texCoords.size()) + " texture coordinates for " +
                                 std::to_string(out.positions.size()) + " vertices");
        for (const Face& f : out.faces)
            for (std::uint16_t v : f.v)
                if (v >= out.positions.size())
                    r_.fail(m.begin, "object \"" + objectName + "\": a face names vertex " + std::to_string(v) + " of " +
                                         std::to_string(out.positions.size()));
        if (!out.faces.empty()) meshes_.push_back(std::move(out));
    }

    void faces(const Chunk& c, Mesh& out) {
        r_.fits(c.begin, c.end, 1, 2, "a face count");
        const std::uint16_t n = r_.u16(c.begin);
        r_.fits(c.begin + 2, c.end, n, 8, "faces");
        triangles_ += n;
        if (triangles_ > options_.limits.maxTriangles)
            r_.fail(c.begin, "more than " + std::to_string(options_.limits.maxTriangles) + " triangles, the limit");
        charge(n * 12ull, "faces of " + out.name);
        out.faces.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = c.begin + 2 + 8 * i;
            out.faces[i].v = {r_.u16(at), r_.u16(at + 2), r_.u16(at + 4)};
        }
        for (const Chunk& s : r_.children(c.begin + 2 + 8 * std::size_t(n), c.end)) {
            if (s.id == kSmoothing) {
                r_.fits(s.begin, s.end, n, 4, "smoothing groups");
                for (std::size_t i = 0; i < n; ++i) out.faces[i].smoothing = r_.u32(s.begin + 4 * i);
                out.smoothingGroups = true;
            } else if (s.id == kFaceMaterial) {
                const auto [materialName, at] = r_.name(s.begin, s.end);
                r_.fits(at, s.end, 1, 2, "a material's face count");
                const std::uint16_t count = r_.u16(at);
                r_.fits(at + 2, s.end, count, 2, "faces of a material");
                const auto it = materialIndex_.find(materialName);
                if (it == materialIndex_.end()) unknownMaterials_.insert(materialName);
                for (std::size_t i = 0; i < count; ++i) {
                    const std::uint16_t f = r_.u16(at + 2 + 2 * i);
                    if (f >= n) r_.fail(at, "material \"" + materialName + "\" names face " + std::to_string(f) + " of " + std::to_string(n));
                    out.faces[f].material = it == materialIndex_.end() ? -1 : it->second;
                }
            }
        }
    }

    void charge(std::uint64_t bytes, const std::string& what) {
        try {
            budget_.charge(bytes, what);
        } catch (const ModelError& e) {
            throw ModelError(name_ + ": " + e.what());
        }
    }

    // The texture a material's map names, next to the file only; DOS-era names
    // differ in case from the files beside them, so a name not found as written
    // is matched without regard to case within the folder.
    int texture(const std::string& file) {
        if (auto it = textureOf_.find(file); it != textureOf_.end()) return it->second;
        int& slot = textureOf_[file] = -1;
        if (!options_.decodeImage) {
            ignored_.insert("textures (no image decoder)");
            return slot;
        }
        const ModelFolder folder(folder_, options_.root, &options_.fileRead);
        std::vector<std::uint8_t> bytes;
        try {
            try {
                bytes = readWithin(folder, file, options_.limits.maxFileBytes, namedBytes_, "texture");
            } catch (const MissingFileError&) {
                const std::string match = caseInsensitiveMatch(file);
                if (match.empty()) throw;
                bytes = readWithin(folder, match, options_.limits.maxFileBytes, namedBytes_, "texture");
            }
            model_.textures.push_back(detail::decodeTexture(bytes, "\"" + file + "\"", options_, budget_));
            slot = static_cast<int>(model_.textures.size() - 1);
        } catch (const MissingFileError& e) {
            model_.warnings.push_back(name_ + ": " + e.what() + " (nor by any case); drawn untextured");
        } catch (const ModelError& e) {
            throw ModelError(name_ + ": " + e.what());
        }
        return slot;
    }

    std::string caseInsensitiveMatch(const std::string& file) {
        if (folder_.empty() || file.find('/') != std::string::npos || file.find('\\') != std::string::npos) return "";
        const auto lower = [](std::string s) {
            std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
            return s;
        };
        if (!listed_) {  // once a load: a file may name many maps
            listed_ = true;
            std::error_code ec;
            for (const auto& entry : std::filesystem::directory_iterator(folder_, ec))
                lowerNames_.emplace(lower(entry.path().filename().string()), entry.path().filename().string());
        }
        const auto it = lowerNames_.find(lower(file));
        return it == lowerNames_.end() ? "" : it->second;
    }

    // Normals by smoothing group, as 3D Studio shades: a corner takes the
    // area-weighted normals of the faces around its vertex that share a
    // smoothing group with its face (and its own); a face in no group is flat.
    // An object whose file gives no groups at all (converters write none;
    // glmark2's models) is smoothed where faces meet within the crease angle,
    // as STL is. Corners of one vertex with the same normal are one vertex.
    void emit(const Mesh& mesh) {
        // A mirroring local matrix: the stored (world) vertices are the object's
        // mirror image, and 3D Studio reverses the faces' order to keep them front-facing.
        const bool mirrored = mesh.local && glm::determinant(*mesh.local) < 0.0;
        const double cosCrease = std::cos(glm::radians(options_.creaseDegrees));
        std::vector<glm::dvec3> faceNormal(mesh.faces.size());
        std::vector<std::vector<std::uint32_t>> facesOf(mesh.positions.size());
        for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
            const auto& v = mesh.faces[f].v;
            const glm::dvec3 a(mesh.positions[v[0]]), b(mesh.positions[v[1]]), c(mesh.positions[v[2]]);
            faceNormal[f] = glm::cross(b - a, c - a) * (mirrored ? -1.0 : 1.0);
            for (std::uint16_t k : v) facesOf[k].push_back(static_cast<std::uint32_t>(f));
        }
        // Each corner looks at every face around its vertex: bounded, so that one
        // vertex shared by 65,535 faces cannot cost minutes (real models: a few dozen).
        std::uint64_t work = 0;
        for (const auto& around : facesOf) work += std::uint64_t(around.size()) * around.size();
        smoothingWork_ += work;
        if (smoothingWork_ > kMaxSmoothingWork)
            throw ModelError(name_ + ": object \"" + mesh.name + "\": its vertices are shared by so many faces that smoothing them " +
                             "would take over " + std::to_string(kMaxSmoothingWork) + " face pairs (a vertex of " +
                             std::to_string(std::max_element(facesOf.begin(), facesOf.end(), [](const auto& a, const auto& b) {
                                 return a.size() < b.size();
                             })->size()) +
                             " faces)");
        std::map<int, Primitive> byMaterial;
        std::map<std::pair<int, std::uint16_t>, std::vector<std::pair<glm::vec3, std::uint32_t>>> made;  // (material, vertex)
        for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
            const Face& face = mesh.faces[f];
            Primitive& p = byMaterial[face.material];
            std::array<std::uint32_t, 3> corner{};
            for (int k = 0; k < 3; ++k) {
                const std::uint16_t v = face.v[std::size_t(k)];
                glm::dvec3 sum = faceNormal[f];
                const glm::dvec3 unit = glm::length(faceNormal[f]) > 0.0 ? glm::normalize(faceNormal[f]) : glm::dvec3(0.0);
                for (std::uint32_t g : facesOf[v]) {
                    if (g == f) continue;
                    const bool together = mesh.smoothingGroups
                                              ? (mesh.faces[g].smoothing & face.smoothing) != 0
                                              : glm::length(faceNormal[g]) > 0.0 && glm::dot(unit, glm::normalize(faceNormal[g])) >= cosCrease;
                    if (together) sum += faceNormal[g];
                }
                const double length = glm::length(sum);
                const glm::vec3 n = length > 0.0 && std::isfinite(length) ? glm::vec3(sum / length) : glm::vec3(0.0f);
                auto& list = made[{face.material, v}];
                std::optional<std::uint32_t> found;
                for (const auto& [normal, index] : list)
                    if (normal == n) found = index;
                if (!found) {
                    found = static_cast<std::uint32_t>(p.positions.size());
                    p.positions.push_back(mesh.positions[v]);
                    p.normals.push_back(n);
                    if (!mesh.texCoords.empty()) p.texCoords.push_back(mesh.texCoords[v]);
                    list.push_back({n, *found});
                }
                corner[std::size_t(k)] = *found;
            }
            if (mirrored) std::swap(corner[1], corner[2]);
            p.indices.insert(p.indices.end(), corner.begin(), corner.end());
        }
        if (mirrored) ++mirroredObjects_;
        if (!mesh.smoothingGroups) ++ungroupedObjects_;
        for (auto& [materialIndex, p] : byMaterial) {
            p.material = materialSlot(materialIndex);
            const PhongMaterial& m = model_.materials[p.material];
            if (m.baseTexture < 0) p.texCoords.clear();  // no texture to place
            else if (p.texCoords.empty()) model_.warnings.push_back(name_ + ": object \"" + mesh.name + "\" has a textured material "
                                                                               "but no texture coordinates; drawn untextured");
            model_.primitives.push_back(std::move(p));
        }
    }

    // The model's material for a 3DS material index (-1: the default, white), made on first use.
    std::uint32_t materialSlot(int index) {
        if (auto it = slotOf_.find(index); it != slotOf_.end()) return it->second;
        PhongMaterial m;  // white, no highlight: model.h's default
        if (index >= 0) {
            m = materials_[std::size_t(index)].phong;
            if (!materials_[std::size_t(index)].map.empty()) m.baseTexture = texture(materials_[std::size_t(index)].map);
        } else {
            m.name = "default";
        }
        model_.materials.push_back(m);
        return slotOf_[index] = static_cast<std::uint32_t>(model_.materials.size() - 1);
    }

    Model finish() {
        model_.name = name_;
        if (meshes_.empty()) {
            std::string holds;
            if (cameras_) holds += std::to_string(cameras_) + " camera(s)";
            if (lights_) holds += (holds.empty() ? "" : " and ") + std::to_string(lights_) + " light(s)";
            throw ModelError(name_ + ": no mesh to draw" + (holds.empty() ? std::string() : "; the file holds " + holds + " only"));
        }
        for (const Mesh& m : meshes_) emit(m);
        if (cameras_ || lights_)
            model_.warnings.push_back(name_ + ": " + std::to_string(cameras_) + " camera(s) and " + std::to_string(lights_) +
                                      " light(s) ignored: the request's camera and light are used");
        if (keyframer_)
            model_.warnings.push_back(name_ + ": the keyframer (animation and hierarchy) is ignored; objects are drawn where "
                                      "their vertices are stored, as 3D Studio's editor shows them");
        if (ungroupedObjects_)
            model_.info.push_back(std::to_string(ungroupedObjects_) + " object(s) without smoothing groups: smoothed where faces meet within " +
                                  std::to_string(static_cast<int>(options_.creaseDegrees)) + " degrees");
        if (mirroredObjects_)
            model_.info.push_back(std::to_string(mirroredObjects_) + " mirrored object(s): their faces reversed, as 3D Studio draws them");
        if (!unknownMaterials_.empty())
            model_.warnings.push_back(name_ + ": faces name " + std::to_string(unknownMaterials_.size()) +
                                      " material(s) the file does not define (\"" + *unknownMaterials_.begin() + "\"...); drawn white");
        if (!ignored_.empty()) {
            std::string list;
            for (const auto& i : ignored_) list += (list.empty() ? "" : ", ") + i;
            model_.warnings.push_back(name_ + ": ignored: " + list);
        }
        detail::finishModel(model_, options_.limits);
        return std::move(model_);
    }

    Reader r_;
    std::span<const std::uint8_t> bytes_;
    std::string folder_, name_;
    const ModelLoadOptions& options_;
    detail::LoadBudget budget_;
    std::vector<MaterialSpec> materials_;
    std::map<std::string, int> materialIndex_;
    std::map<int, std::uint32_t> slotOf_;
    std::map<std::string, int> textureOf_;
    std::set<std::string> unknownMaterials_, ignored_;
    std::vector<Mesh> meshes_;
    std::uint64_t triangles_ = 0, namedBytes_ = 0, smoothingWork_ = 0;
    static constexpr std::uint64_t kMaxSmoothingWork = 64'000'000;  // face pairs around vertices, all objects together
    int cameras_ = 0, lights_ = 0, mirroredObjects_ = 0, ungroupedObjects_ = 0;
    bool keyframer_ = false;
    bool listed_ = false;
    std::map<std::string, std::string> lowerNames_;  // the folder's file names, lower-cased: as they are
    Model model_;
};

}  // namespace

Model parse3ds(std::span<const std::uint8_t> bytes, const std::string& folder, const std::string& name,
               const ModelLoadOptions& options) {
    return TdsLoader(bytes, folder, name, options).load();
}

}  // namespace glserve
