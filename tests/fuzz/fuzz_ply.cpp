// libFuzzer target: the PLY loader (ASCII and both binary byte orders, skipped elements, colours). A model that
// loads must be drawable (model_invariants.h).
#include <cstddef>
#include <cstdint>
#include <span>

#include "model_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    glserve::ModelLoadOptions options;
    options.limits = glserve::fuzz::fuzzLimits();
    try {
        const glserve::Model m = glserve::parsePly(std::span<const std::uint8_t>(data, size), "fuzz.ply", options);
        glserve::fuzz::checkDrawable(m, options.limits);
    } catch (const glserve::ModelError&) {
    }
    return 0;
}
