// libFuzzer target: the mesh loader. A mesh that loads must be drawable:
// indices in range, every normal non-zero, positions finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "model/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const glserve::Mesh mesh = glserve::parseMesh(std::string_view(reinterpret_cast<const char*>(data), size));
        for (auto i : mesh.indices)
            if (i >= mesh.vertices.size()) __builtin_trap();
        for (const auto& v : mesh.vertices) {
            if (!(glm::length(v.normal) > 0.0)) __builtin_trap();
            if (!std::isfinite(v.position.x) || !std::isfinite(v.position.y) || !std::isfinite(v.position.z)) __builtin_trap();
        }
    } catch (const glserve::MeshError&) {
    }
    return 0;
}
