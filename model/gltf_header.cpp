#include "gltf_header.h"

#include <nlohmann/json.hpp>

namespace glserve::detail {

GltfHeader readGltfHeader(std::string_view json) {
    GltfHeader h;
    const nlohmann::json root = nlohmann::json::parse(json, nullptr, false);
    if (root.is_discarded() || !root.is_object()) return h;
    h.parsed = true;
    if (const auto asset = root.find("asset"); asset != root.end() && asset->is_object())
        if (const auto version = asset->find("version"); version != asset->end())
            h.version = version->is_string() ? version->get<std::string>() : version->dump();
    if (const auto required = root.find("extensionsRequired"); required != root.end() && required->is_array())
        for (const auto& e : *required)
            if (e.is_string()) h.extensionsRequired.push_back(e.get<std::string>());
    return h;
}

}  // namespace glserve::detail
