#include "frame_spec.h"

namespace glserve {

namespace {

struct NamedAntialiasing {
    std::string_view name;
    AntialiasingChoice choice;
};

constexpr NamedAntialiasing kAntialiasings[] = {
    {"none", {Antialiasing::Msaa, 0}},          {"msaa2", {Antialiasing::Msaa, 2}},
    {"msaa4", {Antialiasing::Msaa, 4}},         {"msaa2-shader", {Antialiasing::MsaaShader, 2}},
    {"msaa4-shader", {Antialiasing::MsaaShader, 4}}, {"fxaa", {Antialiasing::Fxaa, 0}},
    {"ssaa2", {Antialiasing::Ssaa2, 0}},        {"gpaa", {Antialiasing::Gpaa, 0}},
    {"auto", {Antialiasing::Auto, 0}},
};

}  // namespace

std::optional<AntialiasingChoice> parseAntialiasing(std::string_view name) {
    for (const auto& a : kAntialiasings)
        if (a.name == name) return a.choice;
    return std::nullopt;
}

std::string_view antialiasingName(const AntialiasingChoice& choice) {
    AntialiasingChoice c = choice;
    if (c.method == Antialiasing::Msaa && c.msaaSamples == 1) c.msaaSamples = 0;  // one sample is none
    for (const auto& a : kAntialiasings)
        if (a.choice == c) return a.name;
    return "";
}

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
