// The edges of a triangle mesh where a frame can show a step in colour, for anti-aliasing by analytic coverage.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

// Built once per mesh (every level of detail over the same positions), asked
// per frame. Positions are welded by exact value, so an edge that a texture or
// normal seam splits into two is still one edge between two faces.
// - Seams: an edge whose two faces do not share both vertices (their
//   attributes differ across it), a boundary edge (one face), an edge of three
//   or more faces. The colour may step across them from any view.
// - Smooth edges: two faces sharing both vertices. The colour is continuous
//   across them unless one face turns towards the eye and the other away:
//   then the edge is on the silhouette.
class FeatureEdges {
public:
    FeatureEdges() = default;
    // `levels`: triangle index lists over `positions`, three per face (level 0
    // first). Degenerate faces (two corners at one point, or no area) bound nothing.
    FeatureEdges(std::span<const glm::vec3> positions, const std::vector<std::span<const std::uint32_t>>& levels);

    std::size_t levelCount() const { return levels_.size(); }
    std::size_t seamCount(std::size_t level) const { return levels_.at(level).seams.size(); }
    std::size_t smoothCount(std::size_t level) const { return levels_.at(level).smooth.size(); }
    std::size_t edgeCount() const;  // over every level

    // Appends, for `level` seen from `eye` (model space), every seam and every
    // smooth edge on the silhouette, each as four points: a, b, b, a (the two
    // vertices of a line, each followed by the line's other end).
    void appendVisible(std::size_t level, const glm::dvec3& eye, std::vector<glm::vec3>& out) const;

private:
    struct Edge {
        std::uint32_t a = 0, b = 0;           // welded points
        std::uint32_t face0 = 0, face1 = 0;   // smooth edges: the two faces
    };
    struct Level {
        std::vector<glm::vec3> faceNormals;  // unnormalized, by face
        std::vector<Edge> seams, smooth;
    };
    std::vector<glm::vec3> points_;  // the welded positions
    std::vector<Level> levels_;
};

}  // namespace glserve
