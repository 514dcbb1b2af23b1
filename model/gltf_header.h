// What a glTF's JSON says about itself (version, required extensions), read before the document is.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace glserve::detail {

struct GltfHeader {
    bool parsed = false;          // false: not JSON, or not an object; tinygltf says why
    std::string version;          // asset.version as written; a number (glTF 1.0 files) as its text
    std::vector<std::string> extensionsRequired;
};

// Reads `json` with nlohmann (in its own file: tinygltf carries its own copy)
// for the fields whose absence or value decides the refusal's reason.
GltfHeader readGltfHeader(std::string_view json);

}  // namespace glserve::detail
