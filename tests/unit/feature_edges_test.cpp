// FeatureEdges (model/feature_edges.h): which edges the edge anti-aliasing draws, counted by hand on small meshes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "model/feature_edges.h"

namespace glserve {
namespace {

// The unit cube's 8 corners: bit 0 of the index is x, bit 1 y, bit 2 z.
glm::vec3 corner(int i) { return {float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)}; }

// Its six faces as quads of corners, counter-clockwise from outside.
constexpr std::array<std::array<int, 4>, 6> kQuads = {{
    {0, 2, 3, 1}, {4, 5, 7, 6},  // z = 0, z = 1
    {0, 1, 5, 4}, {2, 6, 7, 3},  // y = 0, y = 1
    {0, 4, 6, 2}, {1, 3, 7, 5},  // x = 0, x = 1
}};

// Smooth: 8 shared vertices, so every edge joins two faces through the same vertices.
void weldedCube(std::vector<glm::vec3>& positions, std::vector<std::uint32_t>& indices) {
    for (int i = 0; i < 8; ++i) positions.push_back(corner(i));
    for (const auto& q : kQuads)
        for (const int c : {q[0], q[1], q[2], q[0], q[2], q[3]}) indices.push_back(std::uint32_t(c));
}

// Flat: 4 vertices of its own per face, with the face's normal (as a file with face normals has it).
void splitCube(std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals, std::vector<std::uint32_t>& indices) {
    for (const auto& q : kQuads) {
        const auto base = std::uint32_t(positions.size());
        const glm::vec3 normal = glm::normalize(glm::cross(corner(q[1]) - corner(q[0]), corner(q[2]) - corner(q[0])));
        for (const int c : q) {
            positions.push_back(corner(c));
            normals.push_back(normal);
        }
        for (const std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + k);
    }
}

std::size_t edgesSeenFrom(const FeatureEdges& edges, glm::dvec3 eye, bool backFacesCulled = false) {
    EdgeLines lines;
    edges.appendVisible(0, eye, backFacesCulled, lines);
    EXPECT_FALSE(lines.overflowed);
    const std::vector<glm::vec3>& out = lines.points;
    EXPECT_EQ(out.size() % 4, 0u);
    for (std::size_t i = 0; i + 3 < out.size(); i += 4) {  // a, b, b, a
        EXPECT_EQ(out[i], out[i + 3]);
        EXPECT_EQ(out[i + 1], out[i + 2]);
    }
    return out.size() / 4;
}

TEST(FeatureEdges, ASplitCubeHasTwelveSeamsAndItsDiagonalsAreSmooth) {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    splitCube(positions, normals, indices);
    const FeatureEdges edges(positions, normals, {}, {indices});
    EXPECT_EQ(edges.seamCount(0), 12u);   // the cube's edges: the normal changes across each
    EXPECT_EQ(edges.smoothCount(0), 6u);  // the quads' diagonals: coplanar, never a silhouette
    EXPECT_EQ(edgesSeenFrom(edges, {5, 0.5, 0.5}), 12u);
    EXPECT_EQ(edgesSeenFrom(edges, {3, 4, 5}), 12u);
    // With back faces culled, the seams between two faces turned away go:
    // facing x = 1 only its four sides stay; from a corner's direction the
    // three faces seen keep their nine edges.
    EXPECT_EQ(edgesSeenFrom(edges, {5, 0.5, 0.5}, true), 4u);
    EXPECT_EQ(edgesSeenFrom(edges, {3, 4, 5}, true), 9u);
}

TEST(FeatureEdges, AWeldedCubeShowsTheEdgesBetweenFacesTurnedToAndFromTheEye) {
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;
    weldedCube(positions, indices);
    const FeatureEdges edges(positions, positions, {}, {indices});  // normals = positions: smooth
    EXPECT_EQ(edges.seamCount(0), 0u);
    EXPECT_EQ(edges.smoothCount(0), 18u);
    // Facing x = 1 head-on: its four sides, between it and the faces seen edge-on (turned away here).
    EXPECT_EQ(edgesSeenFrom(edges, {5, 0.5, 0.5}), 4u);
    // From a corner's direction three faces show: the six edges around them, a hexagon.
    EXPECT_EQ(edgesSeenFrom(edges, {5, 6, 7}), 6u);
}

// A file without indices lists every corner anew: alike vertices are one vertex.
TEST(FeatureEdges, RepeatedVerticesWithTheSameAttributesShareTheirEdgesSmoothly) {
    std::vector<glm::vec3> positions, repeated;
    std::vector<std::uint32_t> indices, iota;
    weldedCube(positions, indices);
    for (const std::uint32_t i : indices) {
        iota.push_back(std::uint32_t(repeated.size()));
        repeated.push_back(positions[i]);
    }
    const FeatureEdges edges(repeated, repeated, {}, {iota});
    EXPECT_EQ(edges.seamCount(0), 0u);
    EXPECT_EQ(edges.smoothCount(0), 18u);
    EXPECT_EQ(edgesSeenFrom(edges, {5, 0.5, 0.5}), 4u);
}

TEST(FeatureEdges, PositionsAreWeldedAcrossASeamAndBoundariesAlwaysShow) {
    // Two triangles over one quad, the shared edge's vertices duplicated with
    // other texture coordinates (a texture seam).
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<glm::vec2> texCoords = {{0, 0}, {1, 0}, {1, 1}, {0.5f, 0}, {1, 0.5f}, {0, 1}};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 3, 4, 5};
    const FeatureEdges edges(positions, {}, texCoords, {indices});
    EXPECT_EQ(edges.seamCount(0), 5u);  // four sides (one face each) and the seam
    EXPECT_EQ(edges.smoothCount(0), 0u);
    EXPECT_EQ(edgesSeenFrom(edges, {0.5, 0.5, -3}), 5u);  // from behind as from the front
}

TEST(FeatureEdges, AnEdgeOfThreeFacesIsASeamAndDegenerateFacesBoundNothing) {
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {2, 0, 0}};
    // Three fins on the edge 0-1, and a face with no area (0, 1, 5 on a line).
    const std::vector<std::uint32_t> indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 1, 5};
    const FeatureEdges edges(positions, {}, {}, {indices});
    EXPECT_EQ(edges.seamCount(0), 7u);  // the shared edge, and each fin's two others
    EXPECT_EQ(edges.smoothCount(0), 0u);
    // From below and in front (-z, -y), with back faces culled, the two fins
    // in the z = 0 plane (normals +z) turn away and the third (normal -y)
    // turns to the eye: the shared edge stays.
    EdgeLines lines;
    edges.appendVisible(0, {0.5, -3.0, -5.0}, true, lines);
    bool shared = false;
    for (std::size_t i = 0; i < lines.points.size(); i += 4)
        shared = shared || (lines.points[i] == glm::vec3(0, 0, 0) && lines.points[i + 1] == glm::vec3(1, 0, 0)) ||
                 (lines.points[i] == glm::vec3(1, 0, 0) && lines.points[i + 1] == glm::vec3(0, 0, 0));
    EXPECT_TRUE(shared) << "the edge of three faces was culled";
}

TEST(FeatureEdges, AFullListTakesNoMoreAndSaysSo) {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    splitCube(positions, normals, indices);
    const FeatureEdges edges(positions, normals, {}, {indices});
    EdgeLines lines;
    lines.maxLines = 12;  // exactly the 12 seams: full, not over
    edges.appendVisible(0, {3, 4, 5}, false, lines);
    EXPECT_EQ(lines.lines(), 12u);
    EXPECT_FALSE(lines.overflowed);
    lines.clear();
    lines.maxLines = 5;
    edges.appendVisible(0, {3, 4, 5}, false, lines);
    EXPECT_EQ(lines.lines(), 5u);
    EXPECT_TRUE(lines.overflowed);
    lines.clear();
    EXPECT_EQ(lines.lines(), 0u);
    EXPECT_FALSE(lines.overflowed);
}

TEST(FeatureEdges, EachLevelHasItsOwnEdgesOverTheSamePositions) {
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;
    weldedCube(positions, indices);
    const std::vector<std::uint32_t> oneTriangle = {0, 2, 3};
    const FeatureEdges edges(positions, {}, {}, {indices, oneTriangle});
    ASSERT_EQ(edges.levelCount(), 2u);
    EXPECT_EQ(edges.smoothCount(0), 18u);
    EXPECT_EQ(edges.seamCount(1), 3u);
    EXPECT_THROW(FeatureEdges(positions, {}, {}, {std::vector<std::uint32_t>{0, 1}}), std::invalid_argument);
    EXPECT_THROW(FeatureEdges(positions, {}, {}, {std::vector<std::uint32_t>{0, 1, 99}}), std::invalid_argument);
    const std::vector<glm::vec3> tooFew(3);
    EXPECT_THROW(FeatureEdges(positions, tooFew, {}, {indices}), std::invalid_argument);
    std::vector<glm::vec3> notFinite = positions;
    notFinite[2].y = std::nanf("");
    EXPECT_THROW(FeatureEdges(notFinite, {}, {}, {indices}), std::invalid_argument);
}

}  // namespace
}  // namespace glserve
