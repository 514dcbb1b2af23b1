// libFuzzer target: the mesh loader. A mesh that loads must be drawable:
// indices in range, every normal non-zero, positions finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "model/paper_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const glserve::Model model = glserve::parsePaperMesh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
        if (model.primitives.size() != 1) __builtin_trap();
        const glserve::Primitive& p = model.primitives[0];
        for (auto i : p.indices)
            if (i >= p.positions.size()) __builtin_trap();
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            if (!(glm::length(p.normals[v]) > 0.0f)) __builtin_trap();
            if (!std::isfinite(p.positions[v].x) || !std::isfinite(p.positions[v].y) || !std::isfinite(p.positions[v].z))
                __builtin_trap();
        }
    } catch (const glserve::MeshError&) {
    }
    return 0;
}
