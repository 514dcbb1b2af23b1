#include "frame_spec.h"

namespace glserve {

std::optional<TextureName> parseTextureName(std::string_view name) {
    for (auto t : {TextureName::Brick, TextureName::Wood, TextureName::None})
        if (textureNameString(t) == name) return t;
    return std::nullopt;
}

std::string_view textureNameString(TextureName name) {
    switch (name) {
        case TextureName::Brick: return "brick";
        case TextureName::Wood: return "wood";
        case TextureName::None: return "none";
    }
    return "none";
}

std::optional<Shading> parseShading(std::string_view name) {
    for (auto s : {Shading::Phong, Shading::Gouraud})
        if (shadingString(s) == name) return s;
    return std::nullopt;
}

std::string_view shadingString(Shading shading) {
    return shading == Shading::Phong ? "phong" : "gouraud";
}

}  // namespace glserve
