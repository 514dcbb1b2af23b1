#include "gltf_header.h"

#include <nlohmann/json.hpp>

namespace glserve::detail {
namespace {

bool isFallback(const nlohmann::json& buffer) {
    const auto extensions = buffer.find("extensions");
    if (extensions == buffer.end() || !extensions->is_object()) return false;
    const auto meshopt = extensions->find("EXT_meshopt_compression");
    if (meshopt == extensions->end() || !meshopt->is_object()) return false;
    const auto fallback = meshopt->find("fallback");
    return fallback != meshopt->end() && fallback->is_boolean() && fallback->get<bool>();
}

// Replaces each fallback buffer's source by a one-byte data URI, so that
// tinygltf loads the document; the loader then decodes into its real length.
std::vector<FallbackBuffer> placeholdFallbacks(nlohmann::json& root) {
    std::vector<FallbackBuffer> fallbacks;
    const auto buffers = root.find("buffers");
    if (buffers == root.end() || !buffers->is_array()) return fallbacks;
    for (std::size_t i = 0; i < buffers->size(); ++i) {
        nlohmann::json& b = (*buffers)[i];
        if (!b.is_object() || !isFallback(b)) continue;
        const auto length = b.find("byteLength");
        if (length == b.end() || !length->is_number_unsigned()) continue;  // tinygltf says what is wrong
        fallbacks.push_back({i, length->get<std::uint64_t>()});
        b["uri"] = "data:application/octet-stream;base64,AA==";
        b["byteLength"] = 1;
    }
    return fallbacks;
}

}  // namespace

GltfHeader readGltfHeader(std::string_view json) {
    GltfHeader h;
    nlohmann::json root = nlohmann::json::parse(json, nullptr, false);
    if (root.is_discarded() || !root.is_object()) return h;
    h.parsed = true;
    if (const auto asset = root.find("asset"); asset != root.end() && asset->is_object())
        if (const auto version = asset->find("version"); version != asset->end())
            h.version = version->is_string() ? version->get<std::string>() : version->dump();
    if (const auto required = root.find("extensionsRequired"); required != root.end() && required->is_array())
        for (const auto& e : *required)
            if (e.is_string()) h.extensionsRequired.push_back(e.get<std::string>());
    h.fallbackBuffers = placeholdFallbacks(root);
    if (!h.fallbackBuffers.empty()) h.loadableJson = root.dump();
    return h;
}

}  // namespace glserve::detail
