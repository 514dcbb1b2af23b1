// What a glTF's JSON says about itself (version, required extensions), read before the document is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glserve::detail {

// A buffer EXT_meshopt_compression marks as a fallback: its bytes are only the
// decoded form of compressed views, and it usually has no uri to load.
struct FallbackBuffer {
    std::size_t index = 0;
    std::uint64_t byteLength = 0;
};

struct GltfHeader {
    bool parsed = false;          // false: not JSON, or not an object; tinygltf says why
    std::string version;          // asset.version as written; a number (glTF 1.0 files) as its text
    std::vector<std::string> extensionsRequired;
    std::vector<FallbackBuffer> fallbackBuffers;
    // The JSON with each fallback buffer replaced by a one-byte data URI, which
    // tinygltf loads (it refuses a buffer with no uri outside a GLB's first one,
    // and a GLB buffer longer than its BIN chunk); empty where none is marked.
    std::optional<std::string> loadableJson;
};

// Reads `json` with nlohmann (in its own file: tinygltf carries its own copy)
// for the fields whose absence or value decides the refusal's reason.
GltfHeader readGltfHeader(std::string_view json);

}  // namespace glserve::detail
