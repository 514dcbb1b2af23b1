#include "shader_variants.h"

#include <stdexcept>
#include <string>
#include <string_view>

namespace glserve {
namespace {

// `text` with `from` replaced by `to`, once; a source that lacks it is a shader
// changed under the test: said, never a variant that silently tests nothing.
std::string replaced(std::string text, std::string_view from, std::string_view to, std::string_view where) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos)
        throw std::logic_error(std::string(where) + " no longer holds \"" + std::string(from) + "\"; update testing/shader_variants.cpp");
    return text.replace(at, from.size(), to);
}

// Declares o_unclamped beside o_color and sets it last in main(), where `lit`, the colour before the clamp, is in scope.
std::string tapped(std::string fragment, std::string_view where) {
    constexpr std::string_view output = "layout(location = 0) out vec4 o_color;\n";
    fragment = replaced(std::move(fragment), output, std::string(output) + "layout(location = 1) out vec4 o_unclamped;\n", where);
    const std::size_t end = fragment.rfind('}');
    if (end == std::string::npos) throw std::logic_error(std::string(where) + " has no main()");
    return fragment.insert(end, "    o_unclamped = vec4(lit, 1.0);\n");
}

}  // namespace

ShaderSources withUnclampedTap(ShaderSources sources) {
    sources.phongFragment = tapped(std::move(sources.phongFragment), "phong.frag");
    sources.gouraudFragment = tapped(std::move(sources.gouraudFragment), "gouraud.frag");
    return sources;
}

ShaderSources withoutPowGuard(ShaderSources sources) {
    sources.lighting = replaced(std::move(sources.lighting), "    return rDotV > 0.0 ? pow(rDotV, shininess) : 0.0;\n",
                                "    return pow(rDotV, shininess);\n", "lighting.glsl");
    return sources;
}

}  // namespace glserve
