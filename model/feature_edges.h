// The edges of a triangle mesh where a frame can show a step in colour, for anti-aliasing by analytic coverage.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

// A frame's edges to draw: a, b, b, a per edge (the two vertices of a line,
// each followed by the line's other end), at most maxLines of them: past that
// a frame holds too many to draw in time or memory (about 1 us and 48 bytes
// a line on llvmpipe), `overflowed` is set and nothing more is added.
struct EdgeLines {
    std::vector<glm::vec3> points;
    std::size_t maxLines = 262'144;
    bool overflowed = false;

    std::size_t lines() const { return points.size() / 4; }
    void clear() {
        points.clear();
        overflowed = false;
    }
};

// Built once per mesh (every level of detail over the same positions), asked
// per frame. Positions are welded by exact value, so an edge that a texture or
// normal seam splits into two is still one edge between two faces.
// - Seams: an edge whose two faces' vertices differ in normal or texture
//   coordinate, a boundary edge (one face), an edge of three or more faces.
//   The colour may step across them from any view.
// - Smooth edges: two faces whose vertices there are alike. The colour is continuous
//   across them unless one face turns towards the eye and the other away:
//   then the edge is on the silhouette.
class FeatureEdges {
public:
    FeatureEdges() = default;
    // `levels`: triangle index lists over `positions`, three per face (level 0
    // first). `normals` and `texCoords`: one per position, or empty; two faces
    // that meet through vertices with equal position, normal and texture
    // coordinate share the edge smoothly, whatever their indices. Degenerate
    // faces (two corners at one point, or no area) bound nothing.
    FeatureEdges(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 std::span<const glm::vec2> texCoords, const std::vector<std::span<const std::uint32_t>>& levels);

    std::size_t levelCount() const { return levels_.size(); }
    std::size_t seamCount(std::size_t level) const { return levels_.at(level).seams.size(); }
    std::size_t smoothCount(std::size_t level) const { return levels_.at(level).smooth.size(); }
    std::size_t edgeCount() const;  // over every level

    // Appends, for `level` seen from `eye` (model space), every seam (but
    // those of two faces that both turn away, where `backFacesCulled`) and every
    // smooth edge on the silhouette, until `out` is full.
    void appendVisible(std::size_t level, const glm::dvec3& eye, bool backFacesCulled, EdgeLines& out) const;

private:
    friend struct ModelCodec;  // the baked file writes and reads these parts as they are
    struct Edge {
        std::uint32_t a = 0, b = 0;           // welded points
        std::uint32_t face0 = 0, face1 = 0;   // its two faces (a boundary's one twice; of three or more, kAnyFace)
    };
    static constexpr std::uint32_t kAnyFace = 0xffffffffu;  // stands for a face that always counts as turned to the eye
    struct Level {
        std::vector<glm::vec3> faceNormals;  // unnormalized, by face
        std::vector<Edge> seams, smooth;
    };
    // One level's faces and edges; `welded` and `vertexClass` by vertex: its
    // point (points_) and its class of equal position, normal and texture coordinate.
    Level buildLevel(std::span<const std::uint32_t> indices, const std::vector<std::uint32_t>& welded,
                     const std::vector<std::uint32_t>& vertexClass) const;

    std::vector<glm::vec3> points_;  // the welded positions
    std::vector<Level> levels_;
};

}  // namespace glserve
