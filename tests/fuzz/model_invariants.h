// What every model that loads must satisfy, whatever the file: the checks the fuzz targets trap on.
#pragma once

#include <cmath>

#include "model/model.h"

namespace glserve::fuzz {

inline bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Traps (a crash libFuzzer keeps) when a loaded model would hand the renderer
// an index out of range, a NaN, a zero normal or a dangling material/texture.
inline void checkDrawable(const Model& m, const ModelLimits& limits) {
    if (m.primitives.empty() || m.triangleCount() > limits.maxTriangles || m.gpuBytes() > limits.maxGpuBytes) __builtin_trap();
    for (const Primitive& p : m.primitives) {
        if (p.indices.empty() || p.indices.size() % 3 != 0) __builtin_trap();
        if (p.normals.size() != p.positions.size()) __builtin_trap();
        if (!p.texCoords.empty() && p.texCoords.size() != p.positions.size()) __builtin_trap();
        if (!p.colors.empty() && p.colors.size() != p.positions.size()) __builtin_trap();
        for (const auto& c : p.colors)
            if (!finite3(c) || c.x < 0.0f || c.x > 1.0f || c.y < 0.0f || c.y > 1.0f || c.z < 0.0f || c.z > 1.0f) __builtin_trap();
        for (auto i : p.indices)
            if (i >= p.positions.size()) __builtin_trap();
        for (const auto& v : p.positions)
            if (!finite3(v)) __builtin_trap();
        for (const auto& n : p.normals)
            if (!finite3(n) || std::abs(glm::length(n) - 1.0f) > 1e-3f) __builtin_trap();
        for (const auto& t : p.texCoords)
            if (!std::isfinite(t.x) || !std::isfinite(t.y)) __builtin_trap();
        if (p.material >= m.materials.size()) __builtin_trap();
    }
    for (const PhongMaterial& mat : m.materials)
        if (mat.baseTexture >= static_cast<int>(m.textures.size()) || mat.baseTexture < -1) __builtin_trap();
    for (const ModelTexture& t : m.textures)
        if (t.image.width < 1 || t.image.height < 1 || t.image.width > limits.maxTextureSide ||
            t.image.height > limits.maxTextureSide || t.image.pixels.size() != t.image.rowBytes() * t.image.height)
            __builtin_trap();
    if (!std::isfinite(m.bounds.radius()) || !(m.bounds.radius() > 0.0)) __builtin_trap();
}

// Small limits keep each run fast; the code paths are the same as the defaults'.
inline ModelLimits fuzzLimits() {
    ModelLimits l;
    l.maxFileBytes = 1 << 20;
    l.maxTriangles = 100'000;
    l.maxTextureSide = 512;
    l.maxNodeDepth = 16;
    l.maxGpuBytes = 64 << 20;
    return l;
}

}  // namespace glserve::fuzz
