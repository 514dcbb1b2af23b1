#include "normal_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <system_error>
#include <thread>

#include "surface_bvh.h"

namespace glserve {
namespace {

// How far from its triangle (in texels of the cell) a texel is baked: a
// bilinear fetch inside the triangle reads texel centres up to one texel
// away on each axis, so up to sqrt(2) from the hypotenuse.
constexpr double kGutterTexels = 1.5;
constexpr double kPi = 3.14159265358979323846;

// The point of the cell's triangle (0, 0), (1, 0), (0, 1) nearest to (x, y):
// its barycentric weights of corners 1 and 2.
glm::dvec2 clampToTriangle(glm::dvec2 p) {
    if (p.x >= 0.0 && p.y >= 0.0 && p.x + p.y <= 1.0) return p;
    // Outside: the nearest point of the three edges.
    auto onSegment = [&](glm::dvec2 a, glm::dvec2 b) {
        const glm::dvec2 ab = b - a;
        return a + ab * std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    };
    const glm::dvec2 candidates[3] = {onSegment({0, 0}, {1, 0}), onSegment({0, 0}, {0, 1}), onSegment({1, 0}, {0, 1})};
    glm::dvec2 best = candidates[0];
    for (const glm::dvec2& q : candidates)
        if (glm::dot(p - q, p - q) < glm::dot(p - best, p - best)) best = q;
    return best;
}

// Barycentric weights of q (on or near the triangle's plane) in triangle a, b, c.
glm::dvec3 barycentric(const glm::dvec3& q, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
    const double d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1);
    const double denominator = d00 * d11 - d01 * d01;
    if (!(std::abs(denominator) > 0.0)) return glm::dvec3(1.0, 0.0, 0.0);  // a sliver: its first corner stands for it
    const double v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
    return glm::dvec3(1.0 - v - w, v, w);
}

// The full surface's normal at the point nearest q within `radius`, among
// triangles facing `facing`; `fallback` if none.
glm::vec3 fullNormalNear(const BakeSource& source, const glm::dvec3& q, const glm::dvec3& facing, double radius,
                         const glm::vec3& fallback) {
    const SurfaceBvh::Closest hit = source.bvh->closest(q, facing, radius, source.sides);
    if (!std::isfinite(hit.distance)) return fallback;
    const std::uint32_t* corner = &source.indices[3 * std::size_t(hit.triangle)];
    const glm::dvec3 w = barycentric(hit.point, source.positions[corner[0]], source.positions[corner[1]],
                                     source.positions[corner[2]]);
    const glm::dvec3 n = w.x * glm::dvec3(source.normals[corner[0]]) + w.y * glm::dvec3(source.normals[corner[1]]) +
                         w.z * glm::dvec3(source.normals[corner[2]]);
    const double length = glm::length(n);
    return length > 0.0 ? glm::vec3(n / length) : fallback;
}

}  // namespace

std::uint32_t encodeNormal(const glm::vec3& n) {
    auto channel = [](float v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 127.5f + 127.5f));
    };
    return channel(n.x) | channel(n.y) << 8 | channel(n.z) << 16 | 0xffu << 24;
}

glm::vec3 decodeNormal(std::uint32_t texel) {
    auto channel = [&](int shift) { return float((texel >> shift) & 0xffu) / 127.5f - 1.0f; };
    return {channel(0), channel(8), channel(16)};
}

namespace {

// The sum of squared angles (radians) between baked and own normals, and over how many texels.
struct Deviation {
    double squaredAngles = 0.0;
    std::size_t texels = 0;
};

// Bakes triangle t's cell of `map` (its size and coordinates already set).
Deviation bakeCell(const BakeSource& source, std::span<const std::uint32_t> levelIndices,
                   std::span<const glm::vec3> levelNormals, double radius, std::size_t t, std::size_t columns,
                   NormalMap& map) {
    const int s = map.cellTexels;
    const double legTexels = s - 2.0;  // corners at 1 and s - 1 texels into the cell
    const std::size_t cellX = (t % columns) * std::size_t(s), cellY = (t / columns) * std::size_t(s);
    const std::uint32_t* corner = &levelIndices[3 * t];
    const glm::dvec3 a(source.positions[corner[0]]), b(source.positions[corner[1]]), c(source.positions[corner[2]]);
    const glm::dvec3 na(levelNormals[corner[0]]), nb(levelNormals[corner[1]]), nc(levelNormals[corner[2]]);
    const glm::dvec3 face = glm::cross(b - a, c - a);
    const double faceLength = glm::length(face);
    const glm::vec3 fallback = faceLength > 0.0 ? glm::vec3(face / faceLength) : glm::vec3(0.0f, 0.0f, 1.0f);
    Deviation deviation;
    for (int j = 0; j < s; ++j)
        for (int i = 0; i < s; ++i) {
            // The texel centre in the triangle's own coordinates (corners 1 and 2's weights).
            const glm::dvec2 local((i + 0.5 - 1.0) / legTexels, (j + 0.5 - 1.0) / legTexels);
            const glm::dvec2 on = clampToTriangle(local);
            if (glm::length(local - on) * legTexels > kGutterTexels) continue;  // never read
            // The side the level's own normals shade, not its winding: a
            // triangle the simplifier folded over still looks outward.
            const glm::dvec3 own = na + (nb - na) * on.x + (nc - na) * on.y;
            const glm::dvec3 facing = own != glm::dvec3(0.0) ? own : face;
            const double ownLength = glm::length(own);
            const glm::vec3 n = fullNormalNear(source, a + (b - a) * on.x + (c - a) * on.y, facing, radius,
                                               ownLength > 0.0 ? glm::vec3(own / ownLength) : fallback);
            map.texels[(cellY + std::size_t(j)) * std::size_t(map.width) + cellX + std::size_t(i)] = encodeNormal(n);
            if (on != local) continue;  // a gutter texel
            const double angle =
                ownLength > 0.0 ? std::acos(std::clamp(glm::dot(own / ownLength, glm::dvec3(n)), -1.0, 1.0)) : kPi;
            deviation.squaredAngles += angle * angle;
            ++deviation.texels;
        }
    return deviation;
}

}  // namespace

std::vector<glm::vec3> triangleSides(std::span<const glm::vec3> normals, std::span<const std::uint32_t> indices) {
    std::vector<glm::vec3> sides(indices.size() / 3);
    for (std::size_t t = 0; t < sides.size(); ++t)
        sides[t] = normals[indices[3 * t]] + normals[indices[3 * t + 1]] + normals[indices[3 * t + 2]];
    return sides;
}

NormalMap bakeNormalMap(const BakeSource& source, std::span<const std::uint32_t> levelIndices,
                        std::span<const glm::vec3> levelNormals, int cellTexels, double searchRadius) {
    const auto start = std::chrono::steady_clock::now();
    NormalMap map;
    const std::size_t triangles = levelIndices.size() / 3;
    if (triangles == 0 || cellTexels < 4 || !source.bvh || levelNormals.size() != source.positions.size()) return map;
    const int s = cellTexels;
    const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(double(triangles))));
    const std::size_t rows = (triangles + columns - 1) / columns;
    map.cellTexels = s;
    map.width = static_cast<int>(columns) * s;
    map.height = static_cast<int>(rows) * s;
    map.texels.assign(std::size_t(map.width) * std::size_t(map.height), encodeNormal(glm::vec3(0.0f, 0.0f, 1.0f)));
    map.coords.resize(3 * triangles);
    const glm::dvec2 corners[3] = {{1.0, 1.0}, {s - 1.0, 1.0}, {1.0, s - 1.0}};
    for (std::size_t t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k)
            map.coords[3 * t + k] = glm::vec2((double((t % columns) * std::size_t(s)) + corners[k].x) / map.width,
                                              (double((t / columns) * std::size_t(s)) + corners[k].y) / map.height);

    // Cells are independent: threads take interleaved runs of them. Each
    // texel is written by one thread; the deviations are summed in run order.
    constexpr std::size_t kRun = 64;
    const std::size_t runs = (triangles + kRun - 1) / kRun;
    const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
    std::vector<Deviation> byRun(runs);
    auto work = [&](std::size_t first) {
        for (std::size_t run = first; run < runs; run += threads)
            for (std::size_t t = run * kRun; t < std::min(triangles, (run + 1) * kRun); ++t) {
                const Deviation d = bakeCell(source, levelIndices, levelNormals, searchRadius, t, columns, map);
                byRun[run].squaredAngles += d.squaredAngles;
                byRun[run].texels += d.texels;
            }
    };
    // Where a thread cannot start (EAGAIN, no memory), this one does its share.
    std::vector<std::jthread> pool;
    std::size_t started = 1;
    try {
        for (; started < std::min(threads, runs); ++started) pool.emplace_back(work, started);
    } catch (const std::exception&) {  // std::system_error, std::bad_alloc
    }
    work(0);
    for (std::jthread& thread : pool) thread.join();
    for (std::size_t i = started; i < std::min(threads, runs); ++i) work(i);
    Deviation total;
    for (const Deviation& d : byRun) {
        total.squaredAngles += d.squaredAngles;
        total.texels += d.texels;
    }
    map.rmsDeviationDegrees = total.texels > 0 ? glm::degrees(std::sqrt(total.squaredAngles / double(total.texels))) : 0.0;
    map.bakeMilliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return map;
}

}  // namespace glserve
