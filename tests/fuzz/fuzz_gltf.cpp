// libFuzzer target: the glTF loader, JSON and GLB (told apart by the magic, as loadModel does).
// Its uris resolve in $GLSERVE_FUZZ_MODEL_DIR (scripts/fuzz.sh: assimp's BoxTextured-glTF folder,
// so buffers and a PNG can be reached and confinement is exercised); unset, every uri is refused.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "codec/image_decode.h"
#include "model_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string folder = std::getenv("GLSERVE_FUZZ_MODEL_DIR") ? std::getenv("GLSERVE_FUZZ_MODEL_DIR") : "";
    glserve::ModelLoadOptions options;
    options.limits = glserve::fuzz::fuzzLimits();
    options.decodeImage = glserve::textureImageDecoder();
    try {
        const glserve::Model m = glserve::parseGltf(std::span(data, size), folder, "fuzz.gltf", options);
        glserve::fuzz::checkDrawable(m, options.limits);
    } catch (const glserve::ModelError&) {
    }
    return 0;
}
