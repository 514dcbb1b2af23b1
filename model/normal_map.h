// A coarse level's normal map: the full surface's normals baked into an atlas of one cell a triangle, so that a level with a fraction of the triangles keeps the full mesh's shading.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace glserve {

class SurfaceBvh;

// Object-space normals (no tangent frames: models are static), RGBA8 with
// n * 0.5 + 0.5 in R, G, B, row 0 at t = 0 (GL's order). Every triangle of
// the level owns a square cell of cellTexels^2 texels; its corners sit at
// (1, 1), (cellTexels - 1, 1) and (1, cellTexels - 1) texels into the cell,
// and each texel within a texel and a half of the triangle holds the full
// surface's normal nearest to the texel's point on it, so that bilinear
// filtering never reads another triangle's cell.
struct NormalMap {
    int width = 0, height = 0;
    int cellTexels = 0;
    std::vector<std::uint32_t> texels;  // width * height, RGBA8 as GL reads it from little-endian memory
    // By corner of the level, in its index order: corner k of triangle t is
    // coords[3 t + k], in [0, 1] texture space.
    std::vector<glm::vec2> coords;
    // The RMS angle between the baked normals and the level's own interpolated
    // vertex normals, over the texels inside triangles: what the map changes.
    double rmsDeviationDegrees = 0.0;
    double bakeMilliseconds = 0.0;
};

// The fine mesh a map is baked from: full-detail positions, unit normals and triangles.
struct BakeSource {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const std::uint32_t> indices;
    const SurfaceBvh* bvh = nullptr;  // over those triangles, named by their index (SurfaceBvh::build with ids)
    // By full triangle: the side it faces, the sum of its vertex normals
    // (triangleSides); empty: its winding.
    std::span<const glm::vec3> sides;
};

// The side each triangle of `indices` faces by its vertex normals, for BakeSource::sides.
std::vector<glm::vec3> triangleSides(std::span<const glm::vec3> normals, std::span<const std::uint32_t> indices);

// Bakes the map of the triangles `levelIndices` (into source.positions):
// each texel takes the interpolated normal at the point of the full surface
// nearest its point on the coarse triangle, among full triangles facing the
// way the level's interpolated normal there does (so that a thin part's far
// side is never taken, and a triangle the simplifier folded over still bakes
// the outside), within searchRadius of it (a few times the level's
// geometric error: what bounds the bake's cost; where nothing qualifies the
// level's own normal is kept). Deterministic; about three quarters of
// cellTexels^2 nearest-point queries a triangle (the triangle and its gutter).
// `levelNormals`: the level's vertex normals (by position, as source.normals).
NormalMap bakeNormalMap(const BakeSource& source, std::span<const std::uint32_t> levelIndices,
                        std::span<const glm::vec3> levelNormals, int cellTexels, double searchRadius);

// The texel value of unit normal n (and back): R, G, B = n * 127.5 + 127.5, A = 255.
std::uint32_t encodeNormal(const glm::vec3& n);
glm::vec3 decodeNormal(std::uint32_t texel);

}  // namespace glserve
