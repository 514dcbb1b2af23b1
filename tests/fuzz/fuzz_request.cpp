// libFuzzer target: the request parser, JSON body and query form. A request
// that parses must resolve to a view and matrices that are all finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "model/paper_mesh.h"
#include "server/api_json.h"
#include "server/render_request.h"

namespace {

void requireFiniteFrame(const glserve::RenderRequest& request) {
    const glserve::Model& house = glserve::builtinHouse();
    const glserve::View view = glserve::resultingView(request, house);
    const glserve::FrameSpec frame = glserve::frameSpecFor(request, view, house, 0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(frame.camera.modelView[c][r]) || !std::isfinite(frame.camera.projection[c][r])) __builtin_trap();
    if (!(std::abs(glserve::norm(view.orientation) - 1.0) < 1e-9)) __builtin_trap();
}

// "a=1&b.c=2,3" as cpp-httplib would hand it over (no percent-decoding here).
std::multimap<std::string, std::string> splitQuery(std::string_view text) {
    std::multimap<std::string, std::string> params;
    while (!text.empty()) {
        const auto amp = text.find('&');
        const std::string_view pair = text.substr(0, amp);
        const auto eq = pair.find('=');
        params.emplace(std::string(pair.substr(0, eq)), eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1)));
        if (amp == std::string_view::npos) break;
        text.remove_prefix(amp + 1);
    }
    return params;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string_view input(reinterpret_cast<const char*>(data) + 1, size - 1);
    const glserve::RequestPolicy policy;
    try {
        // The first byte picks the form, so one corpus reaches both parsers.
        const glserve::RenderRequest request = data[0] % 2 == 0
            ? glserve::parseRenderRequest(input, policy)
            : glserve::renderRequestFromJson(glserve::jsonFromQuery(splitQuery(input)), policy);
        requireFiniteFrame(request);
    } catch (const glserve::RequestError&) {
        // The expected answer to bad input: a 400 naming the field.
    }
    return 0;
}
