// Wavefront OBJ with MTL into a Model: our own strict parser, not tinyobjloader (which passes bad
// indices on, triangulates in quadratic time, reads numbers leniently). Every error names the file and the line.
//
// [SECTION] tokens and numbers
// [SECTION] MTL
// [SECTION] OBJ
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "model.h"
#include "model_build.h"
#include "model_files.h"

namespace glserve {
namespace {

// ---------------------------------------------------------------- [SECTION] tokens and numbers

// The most words one logical line may hold: a face of 2^20 corners, and its "f". A face's
// working lists (words, corners, vertices: about 44 bytes a corner) are not charged to the
// load budget, so this bounds them: a 256 MB file of one "f 1 1 1 ..." line would otherwise
// take some 5 GB.
constexpr std::size_t kMaxWordsPerLine = (std::size_t{1} << 20) + 1;

// One logical line: a trailing backslash joins the next physical line, '#' starts a comment.
class LineReader {
public:
    explicit LineReader(std::string_view text) : text_(text) {}

    // The next line's tokens; false at the end. line() is the first physical line's number.
    bool next(std::vector<std::string_view>& tokens) {
        tokens.clear();
        overflowed_ = false;
        if (pos_ >= text_.size()) return false;
        line_ = physical_ + 1;
        for (;;) {
            const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
            std::string_view raw = text_.substr(pos_, end - pos_);
            pos_ = end + 1;
            ++physical_;
            if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
            if (const std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
            const bool continued = !raw.empty() && raw.back() == '\\';
            if (continued) raw.remove_suffix(1);
            split(raw, tokens);
            if (!continued || pos_ >= text_.size()) return true;
        }
    }

    std::size_t line() const { return line_; }
    // The last line had more than kMaxWordsPerLine words (those past it were dropped).
    bool overflowed() const { return overflowed_; }

private:
    void split(std::string_view s, std::vector<std::string_view>& out) {
        std::size_t i = 0;
        while (i < s.size()) {
            if (out.size() >= kMaxWordsPerLine) {
                overflowed_ = true;
                return;
            }
            while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\v' || s[i] == '\f')) ++i;
            const std::size_t start = i;
            while (i < s.size() && !(s[i] == ' ' || s[i] == '\t' || s[i] == '\v' || s[i] == '\f')) ++i;
            if (i > start) out.push_back(s.substr(start, i - start));
        }
    }

    std::string_view text_;
    std::size_t pos_ = 0, physical_ = 0, line_ = 0;
    bool overflowed_ = false;
};

class Source {
public:
    Source(std::string name) : name_(std::move(name)) {}
    ModelError error(std::size_t line, const std::string& what) const {
        return ModelError(name_ + ": line " + std::to_string(line) + ": " + what);
    }
    const std::string& name() const { return name_; }

private:
    std::string name_;
};

// A whole token as a finite number within 1e30 (from_chars: no locale, no
// hex, nothing left over; "3.1+e2" is refused, not read as 3.1).
double number(std::string_view token, const Source& src, std::size_t line) {
    std::string_view digits = token;
    if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || end != digits.data() + digits.size())
        throw src.error(line, "\"" + std::string(token) + "\" is not a number");
    if (!std::isfinite(v) || std::abs(v) > 1e30)
        throw src.error(line, "\"" + std::string(token) + "\" is not a finite number within 1e30");
    return v;
}

std::string joined(const std::vector<std::string_view>& tokens, std::size_t from) {
    std::string out;
    for (std::size_t i = from; i < tokens.size(); ++i) {
        if (i > from) out += ' ';
        out += tokens[i];
    }
    return out;
}

// An OBJ or MTL file name as written (Windows exporters write ".\tex.jpg"), in '/' form.
std::string fileName(std::string name) {
    std::replace(name.begin(), name.end(), '\\', '/');
    return name;
}

// ---------------------------------------------------------------- [SECTION] MTL

struct MtlMaterial {
    PhongMaterial phong;
    std::string mapKd;  // "" when none
};

glm::dvec3 color(const std::vector<std::string_view>& t, const Source& src, std::size_t line) {
    if (t.size() >= 2 && (t[1] == "spectral" || t[1] == "xyz"))
        throw src.error(line, std::string(t[0]) + " " + std::string(t[1]) + " colours are not supported; give r g b");
    if (t.size() != 2 && t.size() != 4) throw src.error(line, std::string(t[0]) + " wants r g b (or one value)");
    const double r = number(t[1], src, line);
    const glm::dvec3 c = t.size() == 2 ? glm::dvec3(r) : glm::dvec3(r, number(t[2], src, line), number(t[3], src, line));
    return glm::clamp(c, 0.0, 1.0);
}

// map_Kd's options (-s 1 1 1, -clamp on, -bm 0.5, ...) come before the file
// name; skip each and the values after it, keep the rest as the name.
std::string textureName(const std::vector<std::string_view>& t, const Source& src, std::size_t line, bool& hadOptions) {
    std::size_t i = 1;
    while (i < t.size() && t[i].size() > 1 && t[i][0] == '-') {
        hadOptions = true;
        ++i;
        while (i + 1 < t.size() && (t[i] == "on" || t[i] == "off" || std::isdigit(static_cast<unsigned char>(t[i][0])) ||
                                    t[i][0] == '-' || t[i][0] == '.'))
            if (t[i][0] == '-' && t[i].size() > 1 && std::isalpha(static_cast<unsigned char>(t[i][1]))) break;
            else ++i;
    }
    if (i >= t.size()) throw src.error(line, "map_Kd names no file");
    return fileName(joined(t, i));
}

void parseMtl(std::string_view text, const Source& src, std::map<std::string, MtlMaterial>& out,
              std::set<std::string>& ignored) {
    LineReader lines(text);
    std::vector<std::string_view> t;
    MtlMaterial* current = nullptr;
    while (lines.next(t)) {
        if (lines.overflowed())
            throw src.error(lines.line(), "more than " + std::to_string(kMaxWordsPerLine) + " words on one line");
        if (t.empty()) continue;
        const std::size_t line = lines.line();
        const std::string_view key = t[0];
        if (key == "newmtl") {
            if (t.size() < 2) throw src.error(line, "newmtl names no material");
            const std::string name = joined(t, 1);
            current = &out[name];
            *current = {};
            current->phong.name = name;
            // MTL's defaults where a material leaves a coefficient out.
            current->phong.ambient = glm::dvec3(0.2);
            current->phong.diffuse = glm::dvec3(0.8);
            current->phong.specular = glm::dvec3(0.0);
            current->phong.shininess = 0.0;
            continue;
        }
        if (key == "Ka" || key == "Kd" || key == "Ks" || key == "Ns" || key == "map_Kd") {
            if (!current) throw src.error(line, std::string(key) + " before any newmtl");
            if (key == "Ka") current->phong.ambient = color(t, src, line);
            else if (key == "Kd") current->phong.diffuse = color(t, src, line);
            else if (key == "Ks") current->phong.specular = color(t, src, line);
            else if (key == "Ns") {
                if (t.size() != 2) throw src.error(line, "Ns wants one number");
                current->phong.shininess = std::clamp(number(t[1], src, line), 0.0, 10000.0);
            } else {
                bool hadOptions = false;
                current->mapKd = textureName(t, src, line, hadOptions);
                if (hadOptions) ignored.insert("map_Kd options");
            }
            continue;
        }
        ignored.insert("MTL " + std::string(key).substr(0, 16));
    }
}

// ---------------------------------------------------------------- [SECTION] OBJ

// Each of v, vt, vn is counted below 2^21, so a corner packs into one 64-bit key.
constexpr std::size_t kMaxElements = (std::size_t{1} << 21) - 2;

struct Corner {
    std::int64_t v = 0, vt = -1, vn = -1;  // 0-based; -1: absent
};

// One OBJ index: "3" is the third so far, "-1" the latest. Both must name an
// element already defined: checked here, where the count is known (rc10 of
// tinyobjloader let "-5" with 3 vertices through as -2: TALOS-2020-1212).
std::int64_t index(std::string_view token, std::size_t countSoFar, const char* what, const Source& src, std::size_t line) {
    std::int64_t i = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
    if (ec != std::errc() || end != token.data() + token.size() || i == 0)
        throw src.error(line, "\"" + std::string(token) + "\" is not a " + what + " index (a non-zero integer)");
    const std::int64_t count = static_cast<std::int64_t>(countSoFar);
    if (i < 0 ? -i > count : i > count)
        throw src.error(line, std::string(what) + " index " + std::to_string(i) + " is out of range (" +
                                  std::to_string(countSoFar) + " defined so far)");
    return i < 0 ? count + i : i - 1;
}

struct Group {  // the faces of one material, as they become one Primitive
    Primitive primitive;
    std::unordered_map<std::uint64_t, std::uint32_t> vertexOf;  // (v, vt, vn) -> vertex
    bool missingTexCoord = false, missingNormal = false;
};

class ObjParser {
public:
    ObjParser(const std::string& folder, const std::string& name, const ModelLoadOptions& options)
        : folder_(folder), src_(name), options_(options), budget_(options.limits.maxGpuBytes) {
        model_.name = name;
    }

    Model run(std::string_view text) {
        LineReader lines(text);
        std::vector<std::string_view> t;
        while (lines.next(t)) {
            if (lines.overflowed())
                throw src_.error(lines.line(), "more than " + std::to_string(kMaxWordsPerLine) + " words on one line (a face of more corners than that is refused)");
            if (!t.empty()) statement(t, lines.line());
        }
        return finish();
    }

private:
    void statement(const std::vector<std::string_view>& t, std::size_t line) {
        const std::string_view key = t[0];
        if ((key == "v" && positions_.size() >= kMaxElements) || (key == "vt" && texCoords_.size() >= kMaxElements) ||
            (key == "vn" && normals_.size() >= kMaxElements))
            throw src_.error(line, "more than " + std::to_string(kMaxElements) + " \"" + std::string(key) + "\" lines");
        if (key == "v") {
            // x y z, optionally w, or r g b after x y z (a common extension); colours and w are ignored.
            if (t.size() < 4 || t.size() > 8) throw src_.error(line, "v wants x y z");
            positions_.emplace_back(number(t[1], src_, line), number(t[2], src_, line), number(t[3], src_, line));
            for (std::size_t i = 4; i < t.size(); ++i) number(t[i], src_, line);
            if (t.size() > 5) ignored_.insert("vertex colours");
        } else if (key == "vt") {
            if (t.size() < 2 || t.size() > 4) throw src_.error(line, "vt wants u [v [w]]");
            const double u = number(t[1], src_, line), v = t.size() > 2 ? number(t[2], src_, line) : 0.0;
            if (t.size() > 3) number(t[3], src_, line);
            texCoords_.emplace_back(u, v);  // OBJ's v = 0 is the bottom row, as GL's t
        } else if (key == "vn") {
            if (t.size() != 4) throw src_.error(line, "vn wants x y z");
            normals_.emplace_back(number(t[1], src_, line), number(t[2], src_, line), number(t[3], src_, line));
        } else if (key == "f") {
            face(t, line);
        } else if (key == "l" || key == "p") {
            ++skippedElements_;
        } else if (key == "usemtl") {
            if (t.size() < 2) throw src_.error(line, "usemtl names no material");
            useMaterial(joined(t, 1), line);
        } else if (key == "mtllib") {
            if (t.size() < 2) throw src_.error(line, "mtllib names no file");
            // Usually one name; several are separated by spaces, but some
            // exporters write one name with spaces: try the whole rest first.
            const std::string whole = fileName(joined(t, 1));
            if (t.size() == 2 || !tryMtl(whole, line, false))
                for (std::size_t i = 1; i < t.size(); ++i) tryMtl(fileName(std::string(t[i])), line, true);
        } else if (key == "o" || key == "g" || key == "s" || key == "mg") {
            // Objects, groups and smoothing groups do not change what is drawn.
        } else {
            ignored_.insert("OBJ " + std::string(key).substr(0, 16));
        }
    }

    template <class T>
    void charge(std::vector<T>& v, std::size_t extra, const char* what, std::size_t line) {
        try {
            detail::reserveCharged(v, extra, budget_, what);
        } catch (const ModelError& e) {
            throw src_.error(line, e.what());
        }
    }

    // A file the OBJ names: together they may hold what one model file may (limits.maxFileBytes).
    std::vector<std::uint8_t> readNamed(const std::string& file, const char* what) {
        return readWithin(ModelFolder(folder_, options_.root, &options_.fileRead), file, options_.limits.maxFileBytes, namedBytes_, what);
    }

    // A material file that is not there is a warning, and its materials white, as every viewer
    // has it; a name that is refused (outside the folder, absolute) or unreadable is an error.
    bool tryMtl(const std::string& file, std::size_t line, bool required) {
        std::vector<std::uint8_t> bytes;
        try {
            bytes = readNamed(file, "mtllib");
        } catch (const MissingFileError& e) {
            if (!required) return false;
            model_.warnings.push_back(src_.error(line, e.what()).what() + std::string("; its materials are drawn white"));
            return false;
        } catch (const ModelError& e) {
            if (!required) return false;
            throw src_.error(line, e.what());
        }
        const Source mtl(src_.name() + " (mtllib " + file + ")");
        parseMtl(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), mtl, mtl_, ignored_);
        return true;
    }

    void useMaterial(const std::string& name, std::size_t line) {
        if (auto it = groupOf_.find(name); it != groupOf_.end()) {
            current_ = it->second;
            return;
        }
        if (groups_.size() >= options_.limits.maxPrimitives)
            throw src_.error(line, "more than " + std::to_string(options_.limits.maxPrimitives) +
                                       " materials in use, each a draw call: over the limit");
        PhongMaterial phong;  // white, no highlight: the default of model.h
        phong.name = name.empty() ? "default" : name;
        if (auto m = mtl_.find(name); m != mtl_.end()) {
            phong = m->second.phong;
            if (!m->second.mapKd.empty()) phong.baseTexture = texture(m->second.mapKd, line);
        } else if (!name.empty()) {
            unknownMaterials_.insert(name);
        }
        model_.materials.push_back(std::move(phong));
        groups_.emplace_back();
        groups_.back().primitive.material = static_cast<std::uint32_t>(model_.materials.size() - 1);
        current_ = groupOf_[name] = groups_.size() - 1;
    }

    int texture(const std::string& file, std::size_t line) {
        if (auto it = textureOf_.find(file); it != textureOf_.end()) return it->second;
        if (!options_.decodeImage) {
            ignored_.insert("textures (no image decoder)");
            return textureOf_[file] = -1;
        }
        try {
            const auto bytes = readNamed(file, "map_Kd");
            model_.textures.push_back(detail::decodeTexture(bytes, "\"" + file + "\"", options_, budget_));
        } catch (const MissingFileError& e) {  // as a missing .mtl: said, and drawn without it
            model_.warnings.push_back(src_.error(line, e.what()).what() + std::string("; drawn untextured"));
            return textureOf_[file] = -1;
        } catch (const ModelError& e) {
            throw src_.error(line, e.what());
        }
        return textureOf_[file] = static_cast<int>(model_.textures.size() - 1);
    }

    void face(const std::vector<std::string_view>& t, std::size_t line) {
        if (t.size() < 4) throw src_.error(line, "a face needs at least 3 corners");
        if (groups_.empty()) useMaterial("", line);  // faces before any usemtl: the default material
        Group& group = groups_[current_];
        std::vector<Corner> corners;
        corners.reserve(t.size() - 1);
        for (std::size_t i = 1; i < t.size(); ++i) {
            const std::string_view c = t[i];
            const std::size_t s1 = c.find('/');
            const std::size_t s2 = s1 == std::string_view::npos ? s1 : c.find('/', s1 + 1);
            Corner corner;
            corner.v = index(c.substr(0, s1), positions_.size(), "vertex", src_, line);
            if (s1 != std::string_view::npos) {
                const std::string_view vt = c.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
                if (!vt.empty()) corner.vt = index(vt, texCoords_.size(), "texture coordinate", src_, line);
                if (s2 != std::string_view::npos) {
                    const std::string_view vn = c.substr(s2 + 1);
                    if (vn.empty() || vn.find('/') != std::string_view::npos)
                        throw src_.error(line, "corner \"" + std::string(c) + "\" is not v, v/vt, v//vn or v/vt/vn");
                    corner.vn = index(vn, normals_.size(), "normal", src_, line);
                } else if (vt.empty()) {
                    throw src_.error(line, "corner \"" + std::string(c) + "\" is not v, v/vt, v//vn or v/vt/vn");
                }
            }
            corners.push_back(corner);
        }
        std::vector<std::uint32_t> vertices;
        vertices.reserve(corners.size());
        for (const Corner& c : corners) vertices.push_back(vertex(group, c, line));
        // A fan from the first corner: right for convex polygons, which is
        // what exporters write, and linear in the corners (tinyobjloader's
        // ear clipping is quadratic: 0.84 s for one 20,000-corner face, 4x per doubling).
        for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
            const Corner &a = corners[0], &b = corners[i], &c = corners[i + 1];
            if (a.v == b.v || b.v == c.v || a.v == c.v) {
                ++degenerate_;
                continue;
            }
            if (++triangles_ > options_.limits.maxTriangles)
                throw src_.error(line, "over the limit of " + std::to_string(options_.limits.maxTriangles) + " triangles");
            charge(group.primitive.indices, 3, "the faces' indices", line);
            group.primitive.indices.insert(group.primitive.indices.end(), {vertices[0], vertices[i], vertices[i + 1]});
        }
    }

    std::uint32_t vertex(Group& g, const Corner& c, std::size_t line) {
        const std::uint64_t key = static_cast<std::uint64_t>(c.v) << 42 | static_cast<std::uint64_t>(c.vt + 1) << 21 |
                                  static_cast<std::uint64_t>(c.vn + 1);
        Primitive& p = g.primitive;
        auto [it, inserted] = g.vertexOf.try_emplace(key, static_cast<std::uint32_t>(p.positions.size()));
        if (!inserted) return it->second;
        // The position as it is held, and the normal and texture coordinate
        // that every vertex gets by the end (Model::gpuBytes' 32 bytes). The
        // corner table's entry beside it (about 40 bytes) is not charged: it
        // is gone once the file is read.
        charge(p.positions, 1, "the faces' vertices", line);
        try {
            budget_.charge(20, "the faces' vertices");
        } catch (const ModelError& e) {
            throw src_.error(line, e.what());
        }
        p.positions.push_back(glm::vec3(positions_[static_cast<std::size_t>(c.v)]));
        // Texture coordinates and normals are kept once a corner has them; the
        // corners before (and any after without) get (0, 0) and a zero normal,
        // which finishModel replaces by the faces' normal.
        if (c.vt >= 0) {
            if (p.texCoords.size() + 1 < p.positions.size()) g.missingTexCoord = true;
            p.texCoords.resize(p.positions.size() - 1, glm::vec2(0));
            p.texCoords.push_back(glm::vec2(texCoords_[static_cast<std::size_t>(c.vt)]));
        } else if (!p.texCoords.empty()) {
            g.missingTexCoord = true;
        }
        if (c.vn >= 0) {
            if (p.normals.size() + 1 < p.positions.size()) g.missingNormal = true;
            p.normals.resize(p.positions.size() - 1, glm::vec3(0));
            p.normals.push_back(glm::vec3(normals_[static_cast<std::size_t>(c.vn)]));
        } else if (!p.normals.empty()) {
            g.missingNormal = true;
        }
        return it->second;
    }

    Model finish() {
        for (Group& g : groups_) {
            if (g.primitive.indices.empty()) continue;
            Primitive& p = g.primitive;
            if (!p.texCoords.empty()) p.texCoords.resize(p.positions.size(), glm::vec2(0));
            if (!p.normals.empty()) p.normals.resize(p.positions.size(), glm::vec3(0));
            mixedTexCoords_ = mixedTexCoords_ || g.missingTexCoord;
            mixedNormals_ = mixedNormals_ || g.missingNormal;
            g.vertexOf = {};
            model_.primitives.push_back(std::move(p));
        }
        if (skippedElements_)
            model_.warnings.push_back(src_.name() + ": " + std::to_string(skippedElements_) +
                                      " point and line elements (p, l) skipped; only faces are drawn");
        if (degenerate_)
            model_.warnings.push_back(src_.name() + ": " + std::to_string(degenerate_) +
                                      " triangle(s) with a repeated corner dropped");
        if (mixedTexCoords_)
            model_.warnings.push_back(src_.name() + ": some corners lack texture coordinates where others have them; (0, 0) used");
        if (mixedNormals_)
            model_.warnings.push_back(src_.name() + ": some corners lack normals where others have them; computed from the faces");
        if (!unknownMaterials_.empty())
            model_.warnings.push_back(src_.name() + ": usemtl names no material of its mtllib: \"" + *unknownMaterials_.begin() +
                                      "\"" + (unknownMaterials_.size() > 1 ? " and others" : "") + "; drawn white");
        if (!ignored_.empty()) {
            std::string list;
            for (const auto& what : ignored_) list += (list.empty() ? "" : ", ") + what;
            model_.warnings.push_back(src_.name() + ": ignored: " + list);
        }
        if (model_.primitives.empty())
            throw ModelError(src_.name() + ": no triangles to draw" +
                             (skippedElements_ ? " (the file has only points or lines)" : " (the file has no faces)"));
        detail::finishModel(model_, options_.limits);
        return std::move(model_);
    }

    std::string folder_;
    Source src_;
    const ModelLoadOptions& options_;
    Model model_;
    std::vector<glm::dvec3> positions_, normals_;
    std::vector<glm::dvec2> texCoords_;
    std::map<std::string, MtlMaterial> mtl_;
    std::vector<Group> groups_;
    std::map<std::string, std::size_t> groupOf_;
    std::map<std::string, int> textureOf_;
    std::size_t current_ = 0;
    std::size_t triangles_ = 0, degenerate_ = 0, skippedElements_ = 0;
    // The primitives' vertices and indices and the textures, charged as they
    // grow. The v, vt and vn lists are not: each is bounded by kMaxElements
    // and holds at most three times the bytes of its lines in the file.
    detail::LoadBudget budget_;
    std::uint64_t namedBytes_ = 0;  // read so far from the files it names (MTL, textures)
    bool mixedTexCoords_ = false, mixedNormals_ = false;
    std::set<std::string> unknownMaterials_, ignored_;
};

}  // namespace

Model parseObj(std::string_view text, const std::string& folder, const std::string& name, const ModelLoadOptions& options) {
    if (text.size() > options.limits.maxFileBytes)
        throw ModelError(name + ": " + std::to_string(text.size()) + " bytes, over the limit of " +
                         std::to_string(options.limits.maxFileBytes) + " bytes");
    return ObjParser(folder, name, options).run(text);
}

}  // namespace glserve
