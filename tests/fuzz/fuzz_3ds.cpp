// libFuzzer target: the 3D Studio loader (the chunk tree, smoothing groups, materials). Maps name
// files in no folder, so a texture is refused: the walk and the limits are what is fuzzed. A model
// that loads must be drawable (model_invariants.h).
#include <cstddef>
#include <cstdint>
#include <span>

#include "model_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    glserve::ModelLoadOptions options;
    options.limits = glserve::fuzz::fuzzLimits();
    try {
        const glserve::Model m = glserve::parse3ds(std::span<const std::uint8_t>(data, size), "", "fuzz.3ds", options);
        glserve::fuzz::checkDrawable(m, options.limits);
    } catch (const glserve::ModelError&) {
    }
    return 0;
}
