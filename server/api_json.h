// The one place JSON meets structs: request bodies and queries in, views out.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "render_request.h"

namespace glserve {

// What the server accepts, and what it assumes where a request is silent.
struct RequestPolicy {
    long long maxPixels = 2048LL * 2048;  // width * height
    int maxSide = 4096;
    PngOptions png;                       // png.level / png.filter when the request gives none
};

// Parses a JSON body (docs/api.md). Every field optional,
// unknown fields rejected. Throws RequestError naming the field.
RenderRequest parseRenderRequest(std::string_view body, const RequestPolicy& policy);
RenderRequest renderRequestFromJson(const nlohmann::json& body, const RequestPolicy& policy);

// The GET form: nested names joined with dots, vectors comma-separated
// (light.position=1,2,3). Builds the same JSON the body would carry.
nlohmann::json jsonFromQuery(const std::multimap<std::string, std::string>& params);

// The view as the client sends it back: {"orientation", "distance", "fov", "offset"}.
std::string viewToJson(const View& view);

// Every JSON text the server writes: bytes that are not UTF-8 (a file name,
// a client's quoted input) are replaced by U+FFFD, never thrown over.
std::string jsonText(const nlohmann::json& value);

}  // namespace glserve
