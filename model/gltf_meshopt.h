// EXT_meshopt_compression: the compressed buffer views of a loaded glTF, decoded in place.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gltf_header.h"

namespace tinygltf {
class Model;
}

namespace glserve::detail {

// Gives each fallback buffer a view decodes into its declared length (at most
// `maxBytes` in all) and decodes into it, and into any other buffer a view names, every view the
// extension compresses: vertex attributes, triangles and index sequences, with
// the octahedral, quaternion and exponential filters. Every field is checked
// before meshoptimizer (which asserts) sees it; a malformed stream is refused
// with the view's index. Throws ModelError naming `name`.
void decodeMeshoptViews(tinygltf::Model& gltf, const std::vector<FallbackBuffer>& fallbacks, std::uint64_t maxBytes,
                        const std::string& name);

}  // namespace glserve::detail
