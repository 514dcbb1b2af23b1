// libFuzzer target: the OBJ and MTL parser. Input: an OBJ, then "\n#MTL\n", then the MTL written
// as fuzz.mtl in a folder of our own (beside a 2x2 t.png) that the OBJ's mtllib and map_Kd reach.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model_invariants.h"

namespace {

const std::string& folder() {
    static const std::string dir = [] {
        const auto path = std::filesystem::temp_directory_path() / ("glserve-fuzz-obj-" + std::to_string(::getpid()));
        std::filesystem::create_directories(path);
        std::ofstream(path / "t.png", std::ios::binary) << glserve::encodePng(glserve::Image(2, 2));
        return path.string();
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::size_t split = input.find("\n#MTL\n");
    {
        std::ofstream mtl(folder() + "/fuzz.mtl", std::ios::binary | std::ios::trunc);
        if (split != std::string_view::npos) mtl << input.substr(split + 6);
    }
    glserve::ModelLoadOptions options;
    options.limits = glserve::fuzz::fuzzLimits();
    options.decodeImage = glserve::textureImageDecoder();
    try {
        const glserve::Model m = glserve::parseObj(input.substr(0, split), folder(), "fuzz.obj", options);
        glserve::fuzz::checkDrawable(m, options.limits);
    } catch (const glserve::ModelError&) {
    }
    return 0;
}
