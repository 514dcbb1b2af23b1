// 3D Studio (.3ds) into a Model: a strict walk of the chunk tree (each chunk's length checked
// against its parent's end), the mesh objects with their faces, texture coordinates, smoothing
// groups and materials, each mesh's local matrix where it mirrors the object, and the
// keyframer's hierarchy at frame 0, which places the objects it names.
#include <algorithm>
#include <bit>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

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
    kAmbientNode = 0xB001,
    kObjectNode = 0xB002,
    kCameraNode = 0xB003,
    kCameraTargetNode = 0xB004,
    kLightNode = 0xB005,
    kSpotlightTargetNode = 0xB006,
    kSpotlightNode = 0xB007,
    kNodeHeader = 0xB010,
    kPivot = 0xB013,
    kPositionTrack = 0xB020,
    kRotationTrack = 0xB021,
    kScaleTrack = 0xB022,
    kRollTrack = 0xB024,
    kNodeId = 0xB030,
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
    std::optional<glm::dmat4> local;  // the mesh's coordinate system (0x4160): its axes and origin
    bool smoothingGroups = false;     // the file gives them (0x4150); else normals follow the crease angle
};

// One node of the keyframer, its tracks read at frame 0. An object node names the mesh it
// places ("$$$DUMMY": none, a bare frame for its children); camera and light nodes place only
// their children.
struct KeyNode {
    std::uint16_t tag = 0;
    std::size_t at = 0;  // its chunk's offset, for messages
    std::string name;
    std::uint16_t id = 0, parentId = 0xFFFF;  // 0xFFFF: a root
    glm::dvec3 pivot{0.0}, position{0.0}, scale{1.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    double roll = 0.0;  // degrees, of a camera or spotlight
    int parent = -1, target = -1;  // indices into the nodes, -1: none
    int depth = 1;
    glm::dmat4 matrix{1.0};  // where it places its children: its parent's matrix times its own frame
};

// Where the keyframer draws one mesh: the transform from its stored vertices, and whether the
// faces are to be reversed to face out.
struct Placement {
    glm::dmat4 transform{1.0};
    bool reversed = false;
    std::size_t at = 0;  // the node's offset, for messages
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
            else if (c.id == kKeyframer) keyframer(c);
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
        objectNames_.insert(objectName);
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
                    glm::dmat4 local(1.0);  // the x, y and z axes, then the origin
                    for (int col = 0; col < 4; ++col)
                        for (int row = 0; row < 3; ++row) local[col][row] = r_.f32(c.begin + 4 * std::size_t(3 * col + row));
                    out.local = local;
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

    // The keyframer: its node tags, read strictly; the hierarchy is put together in finish().
    void keyframer(const Chunk& k) {
        keyframer_ = true;
        for (const Chunk& c : r_.children(k.begin, k.end)) {
            if (c.id < kAmbientNode || c.id > kSpotlightNode) continue;  // its header, segment and current frame
            if (nodes_.size() >= options_.limits.maxPrimitives)
                r_.fail(c.begin - 6, "more than " + std::to_string(options_.limits.maxPrimitives) + " keyframer nodes, the limit of primitives");
            nodes_.push_back(node(c, static_cast<std::uint16_t>(nodes_.size())));
        }
    }

    // A node tag. Its id is its place among the tags unless a NODE_ID chunk says otherwise (as
    // lib3ds reads it); the header's third word names the parent's id.
    KeyNode node(const Chunk& n, std::uint16_t index) {
        KeyNode out;
        out.tag = n.id;
        out.at = n.begin - 6;
        out.id = index;
        bool named = false;
        for (const Chunk& c : r_.children(n.begin, n.end)) {
            switch (c.id) {
                case kNodeId:
                    r_.fits(c.begin, c.end, 1, 2, "a node id");
                    out.id = r_.u16(c.begin);
                    break;
                case kNodeHeader: {
                    const auto [name, at] = r_.name(c.begin, c.end);
                    r_.fits(at, c.end, 3, 2, "a node header's flags and parent");
                    out.name = name;
                    out.parentId = r_.u16(at + 4);
                    named = true;
                    break;
                }
                case kPivot:
                    r_.fits(c.begin, c.end, 3, 4, "a pivot");
                    out.pivot = finiteVector(c.begin, "a pivot");
                    break;
                case kPositionTrack: out.position = vectorTrack(c, "a position track", glm::dvec3(0.0)); break;
                case kScaleTrack: out.scale = vectorTrack(c, "a scale track", glm::dvec3(1.0)); break;
                case kRotationTrack: out.rotation = rotationTrack(c); break;
                case kRollTrack: {
                    const std::vector<std::size_t> values = keys(c, 1, "a roll track");
                    out.roll = values.empty() ? 0.0 : finite(values.back(), "a roll track");
                    break;
                }
                default: break;
            }
        }
        if (!named) r_.fail(out.at, "a keyframer node (0x" + Reader::hex(n.id) + ") with no header (0xB010) to name what it places");
        return out;
    }

    double finite(std::size_t at, const char* what) const {
        const float v = r_.f32(at);
        if (!std::isfinite(v)) r_.fail(at, std::string(what) + ": a value that is not a finite number");
        return v;
    }
    glm::dvec3 finiteVector(std::size_t at, const char* what) const {
        return {finite(at, what), finite(at + 4, what), finite(at + 8, what)};
    }

    // A track's keys up to the one that holds at frame 0: the key at frame 0, else the first
    // (before its first key a track holds that key, as lib3ds and assimp read it; keys before
    // frame 0 are not interpolated). Each key: its frame, TCB flags, a float for each of the five
    // flags set (tension, continuity, bias, ease to, ease from), then `values` floats. Returns
    // where each kept key's values start; every key is checked to lie within the chunk.
    std::vector<std::size_t> keys(const Chunk& c, std::size_t values, const char* what) const {
        const std::string track(what);
        r_.fits(c.begin, c.end, 1, 14, (track + "'s header").c_str());
        const std::uint32_t count = r_.u32(c.begin + 10);
        std::size_t at = c.begin + 14;
        r_.fits(at, c.end, count, 6 + 4 * values, (track + "'s keys").c_str());  // the least each key takes
        std::vector<std::size_t> all;
        std::optional<std::size_t> atFrameZero;
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::string key = "key " + std::to_string(i) + " of " + track;
            r_.fits(at, c.end, 1, 6, (key + ": its frame and flags").c_str());
            const auto frame = static_cast<std::int32_t>(r_.u32(at));
            const auto spline = static_cast<std::size_t>(std::popcount(unsigned(r_.u16(at + 4) & 0x1F)));
            at += 6;
            r_.fits(at, c.end, spline + values, 4, (key + ": its spline parameters and values").c_str());
            at += 4 * spline;
            all.push_back(at);
            if (frame == 0 && !atFrameZero) atFrameZero = i;
            at += 4 * values;
        }
        if (all.size() > 1) all.resize(atFrameZero.value_or(0) + 1);
        return all;
    }

    glm::dvec3 vectorTrack(const Chunk& c, const char* what, glm::dvec3 none) const {
        const std::vector<std::size_t> values = keys(c, 3, what);
        return values.empty() ? none : finiteVector(values.back(), what);
    }

    // 3D Studio's rotation keys are an angle and an axis, each key relative to the one before
    // (so the rotation at a key is the product of all keys up to it), and the angle turns
    // clockwise about its axis: lib3ds and assimp both negate it. The samples agree:
    // cubes_with_alpha.3DS's Quader01 has 240 degrees about (1, 1, 1) in its track and the
    // axes of a +120 degree turn in its mesh matrix.
    glm::dquat rotationTrack(const Chunk& c) const {
        glm::dquat q(1.0, 0.0, 0.0, 0.0);
        for (std::size_t at : keys(c, 4, "a rotation track")) {
            const double angle = finite(at, "a rotation track");
            const glm::dvec3 axis = finiteVector(at + 4, "a rotation track");
            if (glm::length(axis) < 1e-12) continue;  // no axis: no turn (exporters write 0, 0, 0, 0)
            q = glm::angleAxis(-angle, glm::normalize(axis)) * q;
        }
        return glm::normalize(q);
    }

    static bool isObjectNode(const KeyNode& n) { return n.tag == kObjectNode; }
    static bool isAimed(const KeyNode& n) { return n.tag == kCameraNode || n.tag == kSpotlightNode; }

    // Links each node to its parent (by id) and each camera and spotlight to its target (by
    // name), then places the nodes, parents and targets first. A parent no node has, or an id
    // two nodes share, is said in one line each and the node is a root; a cycle, or nesting
    // deeper than the limit, leaves the whole keyframer unused (said, with the offset): the
    // objects are drawn where their vertices are stored.
    bool linkNodes() {
        std::map<std::uint16_t, int> byId;
        std::map<std::pair<std::uint16_t, std::string>, int> targetOf;  // (target tag, name)
        std::vector<const KeyNode*> sharedIds, orphans;
        for (std::size_t i = 0; i < nodes_.size(); ++i) {
            const KeyNode& n = nodes_[i];
            if (!byId.emplace(n.id, int(i)).second) sharedIds.push_back(&n);
            if (n.tag == kCameraTargetNode || n.tag == kSpotlightTargetNode) targetOf.emplace(std::pair(n.tag, n.name), int(i));
        }
        for (KeyNode& n : nodes_) {
            if (n.parentId != 0xFFFF) {
                const auto it = byId.find(n.parentId);
                if (it == byId.end()) orphans.push_back(&n);
                else n.parent = it->second;
            }
            if (isAimed(n)) {
                const auto it = targetOf.find({std::uint16_t(n.tag == kCameraNode ? kCameraTargetNode : kSpotlightTargetNode), n.name});
                if (it != targetOf.end()) n.target = it->second;
            }
        }
        if (!sharedIds.empty())
            warn(sharedIds[0]->at, std::to_string(sharedIds.size()) + " keyframer node(s) repeat an id another node has (\"" +
                                       sharedIds[0]->name + "\": " + std::to_string(sharedIds[0]->id) + "); children name the first");
        if (!orphans.empty())
            warn(orphans[0]->at, std::to_string(orphans.size()) + " keyframer node(s) name a parent no node has (\"" + orphans[0]->name +
                                     "\": " + std::to_string(orphans[0]->parentId) + "); placed as roots");
        return placeNodes();
    }

    // Places every node after what it depends on (its parent, a camera's target), walking
    // with a stack of its own so that a deep file cannot exhaust the thread's.
    bool placeNodes() {
        enum : std::uint8_t { kWaiting, kOnStack, kPlaced };
        std::vector<std::uint8_t> state(nodes_.size(), kWaiting);
        for (std::size_t start = 0; start < nodes_.size(); ++start) {
            std::vector<int> stack{int(start)};
            while (!stack.empty()) {
                const int i = stack.back();
                if (state[std::size_t(i)] == kPlaced) {
                    stack.pop_back();
                    continue;
                }
                state[std::size_t(i)] = kOnStack;
                const KeyNode& n = nodes_[std::size_t(i)];
                bool ready = true;
                for (int dependency : {n.parent, n.target}) {
                    if (dependency < 0 || state[std::size_t(dependency)] == kPlaced) continue;
                    if (state[std::size_t(dependency)] == kOnStack) {
                        warn(n.at, "keyframer node \"" + n.name + "\" is its own ancestor (a cycle of parents or targets); the keyframer is "
                                   "ignored, objects are drawn where their vertices are stored");
                        return false;
                    }
                    stack.push_back(dependency);
                    ready = false;
                }
                if (!ready) continue;
                if (!place(nodes_[std::size_t(i)])) return false;
                state[std::size_t(i)] = kPlaced;
                stack.pop_back();
            }
        }
        return true;
    }

    // A node's matrix, its parent's (and target's) placed. As lib3ds evaluates them: an object
    // node's frame is T(position) R(rotation) S(scale); its pivot applies to its own mesh only,
    // not to its children (assimp likewise). A light or target node is a point: T(position).
    bool place(KeyNode& n) {
        const glm::dmat4 parent = n.parent < 0 ? glm::dmat4(1.0) : nodes_[std::size_t(n.parent)].matrix;
        n.depth = n.parent < 0 ? 1 : nodes_[std::size_t(n.parent)].depth + 1;
        if (n.depth > options_.limits.maxNodeDepth) {
            warn(n.at, "keyframer node \"" + n.name + "\" is nested " + std::to_string(n.depth) + " deep, over the limit of " +
                           std::to_string(options_.limits.maxNodeDepth) + "; the keyframer is ignored, objects are drawn where their vertices are stored");
            return false;
        }
        const glm::dmat4 at = glm::translate(parent, n.position);
        if (isObjectNode(n)) n.matrix = glm::scale(at * glm::mat4_cast(n.rotation), n.scale);
        else if (isAimed(n)) n.matrix = aimed(n, parent * glm::dvec4(n.position, 1.0));
        else if (n.tag == kAmbientNode) n.matrix = parent;
        else n.matrix = at;
        return true;
    }

    // A camera's (or spotlight's) frame for its children: at its position, looking down its
    // -z at its target, its y toward the world's +z (3D Studio's up). lib3ds gives a camera node
    // its position only; CameraRollAnimWithChildObject.3ds (assimp's sample, a box linked to a
    // camera) shows the child placed in the aimed frame: its stored vertices lie 157.7 from the
    // camera, its track's offset is 157.7 long, and only this frame lines the two up.
    glm::dmat4 aimed(const KeyNode& n, const glm::dvec3& eye) const {
        glm::dmat4 m = glm::translate(glm::dmat4(1.0), eye);
        if (n.target < 0) return m;  // no target: its position only
        const glm::dvec3 look = glm::dvec3(nodes_[std::size_t(n.target)].matrix[3]) - eye;
        if (glm::length(look) < 1e-12) return m;
        const glm::dvec3 forward = glm::normalize(look);
        const glm::dvec3 up = std::abs(forward.z) > 0.999999 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
        const glm::dvec3 x = glm::normalize(glm::cross(forward, up)), y = glm::cross(x, forward);
        m[0] = glm::dvec4(x, 0.0);
        m[1] = glm::dvec4(y, 0.0);
        m[2] = glm::dvec4(-forward, 0.0);
        return m;
    }

    // Where the keyframer draws a mesh: once for each object node that names it (several are
    // instances of it), at node matrix * T(-pivot) * inverse(mesh matrix), since 3D Studio stores
    // the vertices already placed by the mesh matrix. None: where its vertices are stored.
    std::vector<Placement> placements(const Mesh& mesh) {
        std::vector<Placement> out;
        if (!keyframerUsed_) return out;
        const glm::dmat4 local = mesh.local.value_or(glm::dmat4(1.0));
        const auto [first, last] = nodesByName_.equal_range(mesh.name);
        for (auto it = first; it != last; ++it) {
            const KeyNode& n = nodes_[it->second];
            if (!(std::abs(glm::determinant(local)) > 1e-30)) {
                warn(n.at, "object \"" + mesh.name + "\" has a singular local matrix (0x4160); drawn where its vertices are stored");
                return {};
            }
            Placement p;
            p.at = n.at;
            p.transform = n.matrix * glm::translate(glm::dmat4(1.0), -n.pivot) * glm::inverse(local);
            // 3D Studio reverses a mirrored object's faces (its local matrix of determinant -1);
            // a transform that mirrors again turns them back.
            p.reversed = (glm::determinant(local) < 0.0) != (glm::determinant(p.transform) < 0.0);
            out.push_back(p);
        }
        return out;
    }

    void warn(std::size_t at, const std::string& what) {
        model_.warnings.push_back(name_ + ": at byte " + std::to_string(at) + ": " + what);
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
    // `mirrored`: the faces are to be reversed to face out (placements(), storedMirrored()).
    void emit(const Mesh& mesh, bool mirrored) {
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

    // A mirroring local matrix: the stored (world) vertices are the object's
    // mirror image, and 3D Studio reverses the faces' order to keep them front-facing.
    static bool storedMirrored(const Mesh& mesh) { return mesh.local && glm::determinant(*mesh.local) < 0.0; }

    // The mesh with its vertices where the placement puts them.
    Mesh placed(const Mesh& mesh, const Placement& p) const {
        Mesh out = mesh;
        for (glm::vec3& v : out.positions) {
            v = glm::vec3(p.transform * glm::dvec4(v, 1.0));
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                r_.fail(p.at, "keyframer node \"" + mesh.name + "\" places a vertex beyond a float's range");
        }
        return out;
    }

    // Whether a placement moves a vertex by more than 1e-4 of the object's size: float
    // rounding of a mesh matrix the keyframer repeats moves none.
    static bool moved(const Mesh& mesh, const Placement& p) {
        glm::dvec3 low(INFINITY), high(-INFINITY);
        for (const glm::vec3& v : mesh.positions) low = glm::min(low, glm::dvec3(v)), high = glm::max(high, glm::dvec3(v));
        const double size = mesh.positions.empty() ? 0.0 : glm::length(high - low);
        double farthest = 0.0;
        for (const glm::vec3& v : mesh.positions) farthest = std::max(farthest, glm::length(glm::dvec3(p.transform * glm::dvec4(v, 1.0)) - glm::dvec3(v)));
        return farthest > 1e-4 * std::max(size, 1e-30);
    }

    // A second node naming one mesh draws it again: its memory and triangles count again.
    void chargeInstance(const Mesh& mesh, const Placement& p) {
        triangles_ += mesh.faces.size();
        if (triangles_ > options_.limits.maxTriangles)
            r_.fail(p.at, "more than " + std::to_string(options_.limits.maxTriangles) + " triangles with the keyframer's instances, the limit");
        charge(mesh.positions.size() * 32ull + mesh.faces.size() * 12ull, "an instance of " + mesh.name);
    }

    // Object nodes that name no object, and children of a rolled camera (its roll is not
    // applied: no sample shows which way it turns), said once each.
    void warnUnplaced() {
        std::size_t unnamed = 0, rolled = 0;
        const KeyNode *firstUnnamed = nullptr, *firstRolled = nullptr;
        for (const KeyNode& n : nodes_) {
            if (isObjectNode(n) && n.name != "$$$DUMMY" && !objectNames_.count(n.name) && !unnamed++) firstUnnamed = &n;
            if (n.parent >= 0 && isAimed(nodes_[std::size_t(n.parent)]) && nodes_[std::size_t(n.parent)].roll != 0.0 && !rolled++) firstRolled = &n;
        }
        if (firstUnnamed)
            warn(firstUnnamed->at, std::to_string(unnamed) + " keyframer node(s) name no object of the file (\"" + firstUnnamed->name + "\"); ignored");
        if (firstRolled)
            warn(firstRolled->at, std::to_string(rolled) + " keyframer node(s) are children of a rolled camera or spotlight (\"" +
                                     firstRolled->name + "\"); placed as if it were not rolled");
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
        keyframerUsed_ = keyframer_ && linkNodes();
        if (keyframerUsed_) {
            warnUnplaced();
            // Each mesh finds its nodes by name at once: a scan per mesh would be quadratic in a
            // file of many meshes and nodes.
            for (std::size_t i = 0; i < nodes_.size(); ++i)
                if (isObjectNode(nodes_[i])) nodesByName_.emplace(nodes_[i].name, i);
        }
        for (const Mesh& m : meshes_) {
            const std::vector<Placement> where = placements(m);
            if (where.empty()) emit(m, storedMirrored(m));
            for (std::size_t i = 0; i < where.size(); ++i) {
                if (i > 0) chargeInstance(m, where[i]);
                emit(placed(m, where[i]), where[i].reversed);
                ++placedObjects_;
                if (moved(m, where[i])) ++movedObjects_;
            }
        }
        if (cameras_ || lights_)
            model_.warnings.push_back(name_ + ": " + std::to_string(cameras_) + " camera(s) and " + std::to_string(lights_) +
                                      " light(s) ignored: the request's camera and light are used");
        if (placedObjects_)
            model_.info.push_back("the keyframer placed " + std::to_string(placedObjects_) + " object(s) as at frame 0, " +
                                  std::to_string(movedObjects_) + " of them away from where their vertices are stored" +
                                  (placedObjects_ > meshes_.size() ? " (instances included)" : ""));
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
    bool keyframer_ = false, keyframerUsed_ = false;
    std::vector<KeyNode> nodes_;
    std::multimap<std::string, std::size_t> nodesByName_;  // object nodes by the object they name, in file order
    std::set<std::string> objectNames_;  // every object's, meshes, cameras and lights alike
    std::size_t placedObjects_ = 0, movedObjects_ = 0;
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
