// STL (binary and ASCII) into a Model: triangles welded by exact position,
// normals split at a crease angle so that a CAD part keeps its edges sharp.
#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>

#include "model.h"
#include "model_build.h"

namespace glserve {
namespace {

constexpr std::size_t kBinaryHeader = 84;    // 80 bytes of header, the triangle count
constexpr std::size_t kBinaryTriangle = 50;  // normal, three corners (12 floats), 2 attribute bytes

struct Facet {
    glm::vec3 normal;  // as the file says; zero where it says nothing
    std::array<glm::vec3, 3> corners;
};

float readFloat(const std::uint8_t* p) {
    std::uint32_t bits = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

glm::vec3 readVector(const std::uint8_t* p) { return {readFloat(p), readFloat(p + 4), readFloat(p + 8)}; }

std::uint32_t binaryCount(std::span<const std::uint8_t> bytes) {
    return std::uint32_t(bytes[80]) | std::uint32_t(bytes[81]) << 8 | std::uint32_t(bytes[82]) << 16 | std::uint32_t(bytes[83]) << 24;
}

// Binary when the size is exactly what the header's count says: the only
// test that holds, since CAD programs begin binary headers with "solid" too.
bool isBinary(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= kBinaryHeader && bytes.size() == kBinaryHeader + std::uint64_t(binaryCount(bytes)) * kBinaryTriangle;
}

std::vector<Facet> readBinary(std::span<const std::uint8_t> bytes, const std::string& name, const ModelLimits& limits) {
    const std::uint32_t count = binaryCount(bytes);
    if (count > limits.maxTriangles)
        throw ModelError(name + ": " + std::to_string(count) + " triangles, over the limit of " + std::to_string(limits.maxTriangles));
    std::vector<Facet> facets(count);
    for (std::uint32_t t = 0; t < count; ++t) {
        const std::uint8_t* p = bytes.data() + kBinaryHeader + std::size_t(t) * kBinaryTriangle;
        facets[t] = {readVector(p), {readVector(p + 12), readVector(p + 24), readVector(p + 36)}};
    }
    return facets;
}

// The words of an ASCII STL, one at a time, with the line each is on.
class Words {
public:
    explicit Words(std::string_view text) : text_(text) {}
    // The next word, or "" at the end.
    std::string_view next() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
        return text_.substr(start, pos_ - start);
    }
    // The rest of the line (a solid's name), skipped.
    void skipLine() {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    std::size_t line() const { return line_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0, line_ = 1;
};

class AsciiReader {
public:
    AsciiReader(std::string_view text, const std::string& name, const ModelLimits& limits)
        : words_(text), name_(name), limits_(limits) {}

    std::vector<Facet> read() {
        std::vector<Facet> facets;
        int solids = 0;
        for (std::string_view word = words_.next(); !word.empty(); word = words_.next()) {
            if (word != "solid") fail("expected \"solid\", found \"" + std::string(word.substr(0, 40)) + "\"");
            words_.skipLine();
            ++solids;
            for (word = words_.next(); word != "endsolid"; word = words_.next()) {
                if (word != "facet") fail(word.empty() ? "the file ends inside a solid (no \"endsolid\")"
                                                       : "expected \"facet\" or \"endsolid\", found \"" + std::string(word.substr(0, 40)) + "\"");
                if (facets.size() >= limits_.maxTriangles)
                    fail("more than " + std::to_string(limits_.maxTriangles) + " triangles, the limit");
                facets.push_back(facet());
            }
            words_.skipLine();  // endsolid's name
        }
        if (solids == 0) fail("no \"solid\"");
        return facets;
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw ModelError(name_ + ": line " + std::to_string(words_.line()) + ": " + what);
    }
    void expect(std::string_view wanted) {
        const std::string_view word = words_.next();
        if (word != wanted) fail("expected \"" + std::string(wanted) + "\", found \"" + std::string(word.substr(0, 40)) + "\"");
    }
    float number() {
        const std::string_view word = words_.next();
        double v = 0.0;
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), v);
        if (error != std::errc() || end != word.data() + word.size() || !std::isfinite(v) || std::abs(v) > 1e30)
            fail(std::string(1, '"').append(word.substr(0, 40)).append("\" is not a finite number within 1e30"));
        return static_cast<float>(v);
    }
    glm::vec3 vector() {
        const float x = number(), y = number();
        return {x, y, number()};
    }
    // A facet normal is only checked against the winding: exporters write "nan" for degenerate
    // facets, read as none (zero). A corner must be a finite number.
    float lenientNumber() {
        const std::string_view word = words_.next();
        double v = 0.0;
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), v);
        if (error != std::errc() || end != word.data() + word.size()) fail("\"" + std::string(word.substr(0, 40)) + "\" is not a number");
        return std::isfinite(v) && std::abs(v) <= 1e30 ? static_cast<float>(v) : 0.0f;
    }
    Facet facet() {
        Facet f;
        expect("normal");
        const float x = lenientNumber(), y = lenientNumber();
        f.normal = {x, y, lenientNumber()};
        expect("outer");
        expect("loop");
        for (glm::vec3& corner : f.corners) {
            expect("vertex");
            corner = vector();
        }
        expect("endloop");
        expect("endfacet");
        return f;
    }

    Words words_;
    const std::string& name_;
    const ModelLimits& limits_;
};

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The positions' bit patterns as a key (-0 as 0): equal keys are the same point.
std::array<std::uint32_t, 3> positionBits(glm::vec3 p) {
    std::array<std::uint32_t, 3> key;
    for (int k = 0; k < 3; ++k) {
        const float v = p[k] == 0.0f ? 0.0f : p[k];
        std::memcpy(&key[std::size_t(k)], &v, sizeof v);
    }
    return key;
}

// Numbers equal corners alike: ids[c] for corner c = 3 * facet + k, 0.. in order of first appearance.
std::vector<std::uint32_t> weld(const std::vector<Facet>& facets, std::uint32_t& count) {
    const std::size_t corners = facets.size() * 3;
    std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keyed(corners);
    for (std::size_t c = 0; c < corners; ++c) keyed[c] = {positionBits(facets[c / 3].corners[c % 3]), std::uint32_t(c)};
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::uint32_t> first(corners);  // each corner's lowest equal corner
    for (std::size_t i = 0; i < corners; ++i)
        first[keyed[i].second] = i > 0 && keyed[i].first == keyed[i - 1].first ? first[keyed[i - 1].second] : keyed[i].second;
    std::vector<std::uint32_t> ids(corners), numbered(corners, UINT32_MAX);
    count = 0;
    for (std::size_t c = 0; c < corners; ++c) {
        std::uint32_t& id = numbered[first[c]];
        if (id == UINT32_MAX) id = count++;
        ids[c] = id;
    }
    return ids;
}

struct Corners {  // union-find over corners: a set is one output vertex
    std::vector<std::uint32_t> parent;
    explicit Corners(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    }
    void join(std::uint32_t a, std::uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

// Joins the corners of two facets that share an edge at each of its ends when
// their faces meet at no more than the crease angle: the surface is smooth there.
void joinSmoothEdges(const std::vector<std::uint32_t>& ids, const std::vector<glm::dvec3>& faceNormals, double cosCrease,
                     Corners& corners) {
    struct Edge {
        std::uint32_t low, high, corner;  // the welded ends, and the facet's corner at `low`
    };
    std::vector<Edge> edges;
    edges.reserve(ids.size());
    for (std::uint32_t f = 0; f < faceNormals.size(); ++f)
        for (std::uint32_t k = 0; k < 3; ++k) {
            const std::uint32_t a = ids[3 * f + k], b = ids[3 * f + (k + 1) % 3];
            edges.push_back(a < b ? Edge{a, b, 3 * f + k} : Edge{b, a, 3 * f + (k + 1) % 3});
        }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return x.low != y.low ? x.low < y.low : x.high != y.high ? x.high < y.high : x.corner < y.corner;
    });
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high) ++j;
        // Only an edge of exactly two facets: three or more meet at a seam that stays sharp.
        if (j - i == 2) {
            const Edge &x = edges[i], &y = edges[i + 1];
            const std::uint32_t fx = x.corner / 3, fy = y.corner / 3;
            if (glm::dot(faceNormals[fx], faceNormals[fy]) >= cosCrease) {
                // The corner at the other end of each facet's edge.
                const auto other = [&](const Edge& e) {
                    const std::uint32_t f = e.corner / 3;
                    for (std::uint32_t k = 0; k < 3; ++k)
                        if (ids[3 * f + k] == e.high) return 3 * f + k;
                    return e.corner;
                };
                corners.join(x.corner, y.corner);
                corners.join(other(x), other(y));
            }
        }
        i = j;
    }
}

}  // namespace

Model parseStl(std::span<const std::uint8_t> bytes, const std::string& name, const ModelLoadOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto ms = [](Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); };
    std::vector<Facet> facets;
    const bool binary = isBinary(bytes);
    if (binary) {
        facets = readBinary(bytes, name, options.limits);
    } else {
        std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        const std::size_t first = text.find_first_not_of(" \t\r\n");
        if (first == std::string_view::npos || text.substr(first, 5) != "solid") {
            const std::string sizes = bytes.size() >= kBinaryHeader
                                          ? "its header counts " + std::to_string(binaryCount(bytes)) + " triangles, which would be " +
                                                std::to_string(kBinaryHeader + std::uint64_t(binaryCount(bytes)) * kBinaryTriangle) +
                                                " bytes, not " + std::to_string(bytes.size())
                                          : "it has " + std::to_string(bytes.size()) + " bytes, fewer than a binary header's 84";
            throw ModelError(name + ": not an STL file: not binary (" + sizes + ") and not ASCII (it does not begin with \"solid\")");
        }
        facets = AsciiReader(text, name, options.limits).read();
    }
    const double readMs = ms(start);

    Model model;
    model.name = name;
    std::size_t degenerate = 0, flipped = 0;
    std::vector<Facet> kept;
    std::vector<glm::dvec3> faceNormals;  // unit, from the winding
    kept.reserve(facets.size());
    faceNormals.reserve(facets.size());
    for (std::size_t t = 0; t < facets.size(); ++t) {
        const Facet& f = facets[t];
        for (const glm::vec3& c : f.corners)
            if (!finite(c) || glm::length(glm::dvec3(c)) > 1e30)
                throw ModelError(name + ": triangle " + std::to_string(t) + " has a corner that is not a finite number within 1e30");
        const glm::dvec3 a(f.corners[0]), b(f.corners[1]), c(f.corners[2]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double length = glm::length(n);
        if (!(length > 0.0) || !std::isfinite(length)) {
            ++degenerate;  // covers no pixel and has no normal
            continue;
        }
        if (finite(f.normal) && glm::dot(glm::dvec3(f.normal), n) < 0.0) ++flipped;
        kept.push_back(f);
        faceNormals.push_back(n / length);
    }
    if (kept.empty()) throw ModelError(name + ": no triangle with an area to draw");
    if (degenerate)
        model.warnings.push_back(name + ": " + std::to_string(degenerate) + " triangle(s) of zero area dropped");
    if (flipped)
        model.warnings.push_back(name + ": " + std::to_string(flipped) + " facet normal(s) point against their triangle's winding; " +
                                 "the winding decides which side is the front");

    const auto weldStart = Clock::now();
    std::uint32_t points = 0;
    const std::vector<std::uint32_t> ids = weld(kept, points);
    const double weldMs = ms(weldStart);

    const auto splitStart = Clock::now();
    Corners corners(ids.size());
    joinSmoothEdges(ids, faceNormals, std::cos(glm::radians(options.creaseDegrees)), corners);
    Primitive& p = model.primitives.emplace_back();
    std::vector<std::uint32_t> vertexOf(ids.size(), UINT32_MAX);
    std::vector<glm::dvec3> normalSum;
    p.indices.resize(ids.size());
    for (std::uint32_t c = 0; c < ids.size(); ++c) {
        std::uint32_t& v = vertexOf[corners.find(c)];
        if (v == UINT32_MAX) {
            v = static_cast<std::uint32_t>(p.positions.size());
            p.positions.push_back(kept[c / 3].corners[c % 3]);
            normalSum.emplace_back(0.0);
        }
        p.indices[c] = v;
        const Facet& f = kept[c / 3];
        // Area-weighted: the face's cross product, whose length is twice its area.
        normalSum[v] += glm::cross(glm::dvec3(f.corners[1] - f.corners[0]), glm::dvec3(f.corners[2] - f.corners[0]));
    }
    p.normals.resize(p.positions.size());
    for (std::size_t v = 0; v < p.normals.size(); ++v) {
        const double length = glm::length(normalSum[v]);
        p.normals[v] = length > 0.0 ? glm::vec3(normalSum[v] / length) : glm::vec3(0, 0, 1);
    }
    const double splitMs = ms(splitStart);
    detail::LoadBudget budget(options.limits.maxGpuBytes);
    budget.charge(p.positions.size() * 32ull + p.indices.size() * 4ull, name);
    const auto whole = [](double v) { return std::to_string(std::llround(v)); };
    model.info.push_back(std::string(binary ? "binary" : "ASCII") + " STL, " + std::to_string(kept.size()) + " triangles read in " +
                         whole(readMs) + " ms; " + std::to_string(ids.size()) + " corners welded into " + std::to_string(points) +
                         " points in " + whole(weldMs) + " ms; split at " + whole(options.creaseDegrees) + " degrees into " +
                         std::to_string(p.positions.size()) + " vertices in " + whole(splitMs) + " ms");
    detail::finishModel(model, options.limits);
    return model;
}

}  // namespace glserve
