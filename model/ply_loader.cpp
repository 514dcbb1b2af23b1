// PLY (ASCII, binary little- and big-endian) into a Model: a header that declares every element
// and property, checked against the file's size before anything is allocated, then the vertices
// (positions, normals, texture coordinates, colours under their common names) and the faces.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "model.h"
#include "model_build.h"

namespace glserve {
namespace {

enum class Encoding { Ascii, LittleEndian, BigEndian };

enum class Type { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

std::optional<Type> parseType(std::string_view name) {
    if (name == "char" || name == "int8") return Type::Int8;
    if (name == "uchar" || name == "uint8") return Type::Uint8;
    if (name == "short" || name == "int16") return Type::Int16;
    if (name == "ushort" || name == "uint16") return Type::Uint16;
    if (name == "int" || name == "int32") return Type::Int32;
    if (name == "uint" || name == "uint32") return Type::Uint32;
    if (name == "float" || name == "float32") return Type::Float32;
    if (name == "double" || name == "float64") return Type::Float64;
    return std::nullopt;
}

std::size_t sizeOf(Type t) {
    switch (t) {
        case Type::Int8: case Type::Uint8: return 1;
        case Type::Int16: case Type::Uint16: return 2;
        case Type::Int32: case Type::Uint32: case Type::Float32: return 4;
        case Type::Float64: return 8;
    }
    return 1;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

// The largest value of an unsigned integer type, for colours written as integers (255 for uchar).
double unsignedMax(Type t) {
    switch (t) {
        case Type::Int8: return 127.0;
        case Type::Uint8: return 255.0;
        case Type::Int16: return 32767.0;
        case Type::Uint16: return 65535.0;
        case Type::Int32: return 2147483647.0;
        case Type::Uint32: return 4294967295.0;
        default: return 1.0;
    }
}

struct Property {
    std::string name;
    Type type = Type::Float32;        // a scalar's, or a list's items'
    std::optional<Type> countType;    // set: a list
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
    // The fewest bytes one record takes (a list of zero items: its count alone), to check counts against the file.
    std::uint64_t leastBytes(Encoding e) const {
        std::uint64_t n = 0;
        for (const Property& p : properties) n += e == Encoding::Ascii ? 2 : sizeOf(p.countType.value_or(p.type));
        return n;
    }
};

struct Header {
    Encoding encoding = Encoding::Ascii;
    std::vector<Element> elements;
    std::size_t bodyOffset = 0;
    std::vector<std::string> warnings;
};

// Reads the header: every line up to end_header, each a keyword the format has.
Header readHeader(std::string_view text, const std::string& name) {
    constexpr std::size_t kMaxHeader = 64 * 1024;
    const auto fail = [&](std::size_t line, const std::string& what) -> Header {
        throw ModelError(name + ": header line " + std::to_string(line) + ": " + what);
    };
    if (text.substr(0, 4) != "ply\n" && text.substr(0, 5) != "ply\r\n") throw ModelError(name + ": not a PLY file (no \"ply\" line first)");
    Header h;
    bool format = false;
    std::size_t pos = 0, line = 0;
    while (true) {
        if (pos > kMaxHeader) return fail(line, "no end_header within the first 64 KiB");
        const std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) return fail(line + 1, "the file ends inside the header (no end_header)");
        std::string_view l = text.substr(pos, end - pos);
        if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
        pos = end + 1;
        ++line;
        std::vector<std::string_view> w;
        for (std::size_t i = 0; i < l.size();) {
            while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
            const std::size_t start = i;
            while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
            if (i > start) w.push_back(l.substr(start, i - start));
        }
        if (w.empty()) continue;
        const std::string_view key = w[0];
        if (line == 1 && key == "ply") continue;
        if (key == "comment" || key == "obj_info") continue;
        if (key == "end_header") break;
        if (key == "format") {
            if (w.size() != 3 || w[2] != "1.0") return fail(line, "expected \"format ENCODING 1.0\"");
            if (w[1] == "ascii") h.encoding = Encoding::Ascii;
            else if (w[1] == "binary_little_endian") h.encoding = Encoding::LittleEndian;
            else if (w[1] == "binary_big_endian") h.encoding = Encoding::BigEndian;
            else return fail(line, "unknown format \"" + std::string(w[1]) + "\"");
            format = true;
        } else if (key == "element") {
            std::uint64_t count = 0;
            if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ptr != w[2].data() + w[2].size())
                return fail(line, "expected \"element NAME COUNT\"");
            h.elements.push_back({std::string(w[1]), count, {}});
        } else if (key == "property") {
            if (h.elements.empty()) return fail(line, "a property before any element");
            Property p;
            if (w.size() == 5 && w[1] == "list") {
                const auto count = parseType(w[2]), item = parseType(w[3]);
                if (!count || !item || !isInteger(*count)) return fail(line, "a list needs an integer count type and an item type");
                p = {std::string(w[4]), *item, *count};
            } else if (w.size() == 3) {
                const auto type = parseType(w[1]);
                if (!type) return fail(line, "unknown type \"" + std::string(w[1]) + "\"");
                p = {std::string(w[2]), *type, std::nullopt};
            } else {
                return fail(line, "expected \"property TYPE NAME\" or \"property list COUNT ITEM NAME\"");
            }
            h.elements.back().properties.push_back(std::move(p));
        } else {
            // Blender 2.4 wrote its banner without "comment": a line that declares nothing changes no byte of the data.
            h.warnings.push_back(name + ": header line " + std::to_string(line) + " starts with \"" + std::string(key.substr(0, 40)) +
                                 "\", no PLY keyword; read as a comment");
        }
    }
    if (!format) throw ModelError(name + ": the header has no format line");
    h.bodyOffset = pos;
    return h;
}

// The body's values one at a time, as the header's types say, in either encoding.
class Values {
public:
    Values(std::span<const std::uint8_t> body, Encoding encoding, const std::string& name)
        : body_(body), encoding_(encoding), name_(name) {}

    double next(Type type) {
        if (encoding_ == Encoding::Ascii) return word(type);
        const std::size_t n = sizeOf(type);
        if (pos_ + n > body_.size()) fail("the file ends in the middle of the data");
        std::uint8_t b[8];
        std::memcpy(b, body_.data() + pos_, n);
        pos_ += n;
        if ((encoding_ == Encoding::BigEndian) == (std::endian::native == std::endian::little)) std::reverse(b, b + n);
        switch (type) {
            case Type::Int8: return double(std::int8_t(b[0]));
            case Type::Uint8: return double(b[0]);
            case Type::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
            case Type::Uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
            case Type::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
            case Type::Uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
            case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
            case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0.0;
    }
    std::size_t offset() const { return pos_; }
    std::size_t left() const { return body_.size() - pos_; }
    [[noreturn]] void fail(const std::string& what) const {
        throw ModelError(name_ + ": at byte " + std::to_string(pos_) + " of the data: " + what);
    }

private:
    double word(Type type) {
        while (pos_ < body_.size() && std::isspace(body_[pos_])) ++pos_;
        const char* start = reinterpret_cast<const char*>(body_.data()) + pos_;
        std::size_t n = 0;
        while (pos_ + n < body_.size() && !std::isspace(body_[pos_ + n])) ++n;
        if (n == 0) fail("the file ends in the middle of the data");
        double v = 0.0;
        const auto [end, error] = std::from_chars(start, start + n, v);
        if (error != std::errc() || end != start + n) fail("\"" + std::string(start, std::min<std::size_t>(n, 40)) + "\" is not a number");
        if (isInteger(type) && v != std::floor(v)) fail("\"" + std::string(start, std::min<std::size_t>(n, 40)) + "\" is not an integer");
        pos_ += n;
        return v;
    }

    std::span<const std::uint8_t> body_;
    Encoding encoding_;
    const std::string& name_;
    std::size_t pos_ = 0;
};

// Where each vertex property goes: a position, normal, texture coordinate or colour component, or nowhere.
struct VertexLayout {
    std::array<int, 3> position{-1, -1, -1}, normal{-1, -1, -1}, color{-1, -1, -1};
    std::array<int, 2> texCoord{-1, -1};
};

VertexLayout layoutOf(const Element& vertex) {
    VertexLayout l;
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
        const Property& p = vertex.properties[i];
        if (p.countType) continue;  // a list on a vertex: skipped
        const int k = static_cast<int>(i);
        const std::string& n = p.name;
        if (n == "x") l.position[0] = k;
        else if (n == "y") l.position[1] = k;
        else if (n == "z") l.position[2] = k;
        else if (n == "nx") l.normal[0] = k;
        else if (n == "ny") l.normal[1] = k;
        else if (n == "nz") l.normal[2] = k;
        else if (n == "s" || n == "u" || n == "texture_u" || n == "texture_s") l.texCoord[0] = k;
        else if (n == "t" || n == "v" || n == "texture_v" || n == "texture_t") l.texCoord[1] = k;
        else if (n == "red" || n == "diffuse_red") l.color[0] = k;
        else if (n == "green" || n == "diffuse_green") l.color[1] = k;
        else if (n == "blue" || n == "diffuse_blue") l.color[2] = k;
    }
    return l;
}

// Vertices equal in every attribute are one vertex: exporters write a vertex per face corner
// (Blender's PLY does), which would leave every triangle a surface of its own to the LOD
// simplifier, the collision BVH and the culling's closed-surface test. Lossless: the picture is the same.
std::size_t weldEqualVertices(Primitive& p) {
    struct Key {  // bit patterns, -0 made +0: equal keys hash alike
        std::array<std::uint32_t, 11> v;
        bool operator==(const Key&) const = default;
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            std::uint64_t h = 0xcbf29ce484222325ull;
            for (std::uint32_t bits : k.v) h = (h ^ bits) * 0x100000001b3ull;
            return static_cast<std::size_t>(h);
        }
    };
    std::unordered_map<Key, std::uint32_t, Hash> first;
    first.reserve(p.positions.size());
    std::vector<std::uint32_t> remap(p.positions.size());
    Primitive out;
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        Key k{};
        const glm::vec3 n = p.normals.empty() ? glm::vec3(0) : p.normals[i];
        const glm::vec2 t = p.texCoords.empty() ? glm::vec2(0) : p.texCoords[i];
        const glm::vec3 c = p.colors.empty() ? glm::vec3(0) : p.colors[i];
        const float fields[11] = {p.positions[i].x, p.positions[i].y, p.positions[i].z, n.x, n.y, n.z, t.x, t.y, c.x, c.y, c.z};
        for (std::size_t f = 0; f < 11; ++f) {
            const float v = fields[f] + 0.0f;  // -0 + 0 is +0
            std::memcpy(&k.v[f], &v, 4);
        }
        const auto [it, fresh] = first.try_emplace(k, static_cast<std::uint32_t>(out.positions.size()));
        if (fresh) {
            out.positions.push_back(p.positions[i]);
            if (!p.normals.empty()) out.normals.push_back(p.normals[i]);
            if (!p.texCoords.empty()) out.texCoords.push_back(p.texCoords[i]);
            if (!p.colors.empty()) out.colors.push_back(p.colors[i]);
        }
        remap[i] = it->second;
    }
    const std::size_t merged = p.positions.size() - out.positions.size();
    if (merged == 0) return 0;
    for (std::uint32_t& index : p.indices) index = remap[index];
    p.positions = std::move(out.positions);
    p.normals = std::move(out.normals);
    p.texCoords = std::move(out.texCoords);
    p.colors = std::move(out.colors);
    return merged;
}

bool complete(const auto& indices) {
    return std::all_of(indices.begin(), indices.end(), [](int i) { return i >= 0; });
}

}  // namespace

Model parsePly(std::span<const std::uint8_t> bytes, const std::string& name, const ModelLoadOptions& options) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const Header h = readHeader(text, name);
    const std::uint64_t bodyBytes = bytes.size() - h.bodyOffset;
    const Element* vertex = nullptr;
    const Element* face = nullptr;
    for (const Element& e : h.elements) {
        if (e.name == "vertex" && !vertex) vertex = &e;
        if (e.name == "face" && !face) face = &e;
    }
    if (!vertex || vertex->count == 0) throw ModelError(name + ": no vertices");
    const VertexLayout layout = layoutOf(*vertex);
    if (!complete(layout.position)) throw ModelError(name + ": the vertex element lacks x, y or z");
    int indexProperty = -1;
    if (face)
        for (std::size_t i = 0; i < face->properties.size(); ++i)
            if (face->properties[i].countType && (face->properties[i].name == "vertex_indices" || face->properties[i].name == "vertex_index"))
                indexProperty = static_cast<int>(i);
    const bool listOnVertices = std::any_of(vertex->properties.begin(), vertex->properties.end(), [](const Property& p) {
        return p.countType && (p.name == "vertex_indices" || p.name == "vertex_index");
    });
    if ((!face || face->count == 0) && listOnVertices)
        throw ModelError(name + ": the vertex_indices list is declared on the vertex element, not on a face element: no faces to draw");
    if (!face || face->count == 0)
        throw ModelError(name + ": no faces: a point cloud of " + std::to_string(vertex->count) +
                         " vertices, and glserve draws surfaces");
    if (indexProperty < 0) throw ModelError(name + ": the face element has no vertex_indices (or vertex_index) list");
    if (!isInteger(face->properties[std::size_t(indexProperty)].type))
        throw ModelError(name + ": the face element's vertex indices are not of an integer type");
    for (const Element& e : h.elements) {
        // Every count against the bytes left: a header cannot make us allocate past the file.
        if (e.properties.empty() && e.count > 0) throw ModelError(name + ": element \"" + e.name + "\" has no properties");
        if (e.count > bodyBytes / std::max<std::uint64_t>(e.leastBytes(h.encoding), 1))
            throw ModelError(name + ": element \"" + e.name + "\" claims " + std::to_string(e.count) + " records, more than the " +
                             std::to_string(bodyBytes) + " bytes of data can hold");
    }

    Model model;
    model.name = name;
    model.warnings = h.warnings;
    detail::LoadBudget budget(options.limits.maxGpuBytes);
    Primitive& p = model.primitives.emplace_back();
    const bool normals = complete(layout.normal), texCoords = complete(layout.texCoord), colors = complete(layout.color);
    budget.charge(vertex->count * (32ull + (colors ? 12ull : 0ull)), "the vertices");
    p.positions.reserve(vertex->count);
    if (normals) p.normals.reserve(vertex->count);
    if (texCoords) p.texCoords.reserve(vertex->count);
    if (colors) p.colors.reserve(vertex->count);
    Values values(bytes.subspan(h.bodyOffset), h.encoding, name);
    std::vector<double> record;
    std::size_t nonFinite = 0, largePolygons = 0, smallPolygons = 0;
    for (const Element& e : h.elements) {
        for (std::uint64_t r = 0; r < e.count; ++r) {
            if (&e == vertex) {
                record.assign(e.properties.size(), 0.0);
                for (std::size_t i = 0; i < e.properties.size(); ++i) {
                    const Property& prop = e.properties[i];
                    if (prop.countType) {
                        const double n = values.next(*prop.countType);
                        if (n < 0 || n > double(values.left())) values.fail("a list of " + std::to_string(n) + " items");
                        for (std::uint64_t k = 0; k < std::uint64_t(n); ++k) values.next(prop.type);
                    } else {
                        record[i] = values.next(prop.type);
                    }
                }
                const auto at = [&](int k) { return record[std::size_t(k)]; };
                for (std::size_t i = 0; i < record.size(); ++i)  // past float's range, a conversion is undefined
                    if (!(std::abs(record[i]) <= 1e30)) values.fail("vertex " + std::to_string(r) + ": " + e.properties[i].name +
                                                                 " is not a finite number within 1e30");
                const glm::dvec3 position(at(layout.position[0]), at(layout.position[1]), at(layout.position[2]));
                if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) ++nonFinite;
                p.positions.emplace_back(position);
                if (normals) p.normals.emplace_back(glm::dvec3(at(layout.normal[0]), at(layout.normal[1]), at(layout.normal[2])));
                if (texCoords) p.texCoords.emplace_back(glm::dvec2(at(layout.texCoord[0]), at(layout.texCoord[1])));
                if (colors) {
                    glm::vec3 c;
                    for (int k = 0; k < 3; ++k) {
                        const Type t = e.properties[std::size_t(layout.color[std::size_t(k)])].type;
                        c[k] = float(std::clamp(at(layout.color[std::size_t(k)]) / (isInteger(t) ? unsignedMax(t) : 1.0), 0.0, 1.0));
                    }
                    p.colors.push_back(c);
                }
            } else if (&e == face) {
                for (std::size_t i = 0; i < e.properties.size(); ++i) {
                    const Property& prop = e.properties[i];
                    if (!prop.countType) {
                        values.next(prop.type);
                        continue;
                    }
                    const double n = values.next(*prop.countType);
                    if (n < 0 || n > double(values.left())) values.fail("a list of " + std::to_string(n) + " items");
                    const std::size_t corners = std::size_t(n);
                    if (int(i) != indexProperty) {
                        for (std::size_t k = 0; k < corners; ++k) values.next(prop.type);
                        continue;
                    }
                    if (corners < 3) ++smallPolygons;
                    if (corners > 3) ++largePolygons;
                    std::uint32_t first = 0, previous = 0;
                    for (std::size_t k = 0; k < corners; ++k) {
                        const double v = values.next(prop.type);
                        if (!(v >= 0.0) || v >= double(vertex->count)) {
                            char shown[32];  // any double, as the file gave it: a cast of 1e62 to an integer is undefined
                            std::snprintf(shown, sizeof shown, "%.17g", v);
                            values.fail("face " + std::to_string(r) + ": vertex index " + shown + " is out of range (" +
                                        std::to_string(vertex->count) + " vertices)");
                        }
                        const auto index = static_cast<std::uint32_t>(v);
                        if (k == 0) first = index;
                        if (k >= 2) {  // a fan: polygons are convex in the files that have them
                            if (p.indices.size() / 3 >= options.limits.maxTriangles)
                                throw ModelError(name + ": more than " + std::to_string(options.limits.maxTriangles) +
                                                 " triangles, over the limit");
                            detail::reserveCharged(p.indices, 3, budget, "the faces");
                            p.indices.insert(p.indices.end(), {first, previous, index});
                        }
                        previous = index;
                    }
                }
            } else {
                for (const Property& prop : e.properties) {
                    if (!prop.countType) {
                        values.next(prop.type);
                        continue;
                    }
                    const double n = values.next(*prop.countType);
                    if (n < 0 || n > double(values.left())) values.fail("a list of " + std::to_string(n) + " items");
                    for (std::uint64_t k = 0; k < std::uint64_t(n); ++k) values.next(prop.type);
                }
            }
        }
    }
    if (nonFinite) throw ModelError(name + ": " + std::to_string(nonFinite) + " vertex position(s) are not finite numbers");
    if (const std::size_t merged = weldEqualVertices(p))
        model.info.push_back(std::to_string(merged) + " vertices equal in every attribute to an earlier one merged");
    if (smallPolygons) model.warnings.push_back(name + ": " + std::to_string(smallPolygons) + " face(s) of fewer than 3 corners skipped");
    if (largePolygons)
        model.warnings.push_back(name + ": " + std::to_string(largePolygons) + " polygon(s) of more than 3 corners drawn as fans");
    if (colors) model.info.push_back("vertex colours: the diffuse and ambient colour of every vertex");
    model.info.push_back(std::string(h.encoding == Encoding::Ascii ? "ASCII" : h.encoding == Encoding::LittleEndian
                                                                                   ? "binary little-endian"
                                                                                   : "binary big-endian") +
                         " PLY, " + std::to_string(p.positions.size()) + " vertices, " + std::to_string(p.indices.size() / 3) +
                         " triangles" + (normals ? ", normals" : "") + (texCoords ? ", texture coordinates" : "") +
                         (colors ? ", colours" : ""));
    detail::finishModel(model, options.limits);
    return model;
}

}  // namespace glserve
