// What one frame needs, and nothing else: camera matrices, light, material, size, quality.
#pragma once

#include <memory>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "camera.h"

namespace glserve {

struct Model;

// One point light, in eye space (the paper's eye sits at the origin).
struct Light {
    glm::dvec3 position{0.0, 0.0, 2.0};
    glm::dvec3 ambient{0.2};   // Ia
    glm::dvec3 diffuse{0.8};   // Id
    glm::dvec3 specular{1.0};  // Is
};

struct Material {
    glm::dvec3 ambient{1.0};   // Ka
    glm::dvec3 diffuse{1.0};   // Kd
    glm::dvec3 specular{1.0};  // Ks
    double shininess = 32.0;   // n; 0 is legal (then the specular weight is 1 where N.L > 0)
};

enum class TextureName { Brick, Wood, None };
enum class Shading { Phong, Gouraud };
enum class TextureFilter { Nearest, Bilinear, Trilinear };

// How a frame's edges are anti-aliased (issue 12; bench/results/antialiasing.md).
enum class Antialiasing {
    Msaa,        // FrameSpec::msaaSamples per pixel (0 or 1: none), resolved by glBlitFramebuffer
    MsaaShader,  // msaaSamples (2 or 4) per pixel in a multisampled texture, averaged by a shader (GLES 3.1)
    Fxaa,        // one sample per pixel, then an edge filter over the frame (shaders/fxaa.frag)
    Ssaa2,       // 2x2 samples per pixel: drawn at twice the width and height, averaged down
    Gpaa,        // one sample per pixel, then the mesh's feature edges drawn as lines that blend each pixel they
                 // cross with its neighbour by the share the edge cuts off (shaders/edge_aa.frag)
    // The request's default: Gpaa where the model says so (Model::autoGpaa:
    // the house), else chosen per frame by what it draws (Renderer::
    // resolvedAntialiasing, kGpaaSeamsPerPixel): gpaa where the selected
    // levels have few seams and triangles a pixel (smooth surfaces, a box),
    // else SSAA 2x2 where they have many triangles a pixel and MSAA 4 where
    // few (faceted and CAD models, whose seams lie closer than a pixel: the
    // engine's edge RMSE 15.0 with gpaa, 7.0 with MSAA 4, 7.3 with SSAA 2x2
    // in 0.5-0.7 of MSAA 4's time, other dense models 0.5-0.95; AutoAntialiasingGLTest).
    Auto,
};

// A request's `aa` name: the method and its sample count.
struct AntialiasingChoice {
    Antialiasing method = Antialiasing::Msaa;
    int msaaSamples = 0;
    bool operator==(const AntialiasingChoice&) const = default;
};

// "none", "msaa2", "msaa4", "msaa2-shader", "msaa4-shader", "fxaa", "ssaa2", "gpaa", "auto".
std::optional<AntialiasingChoice> parseAntialiasing(std::string_view name);
std::string_view antialiasingName(const AntialiasingChoice& choice);  // "" for a choice without a name
inline constexpr std::string_view kAntialiasingNames = "auto, none, msaa2, msaa4, msaa2-shader, msaa4-shader, fxaa, ssaa2, gpaa";

std::optional<TextureName> parseTextureName(std::string_view name);
std::string_view textureNameString(TextureName name);
std::optional<Shading> parseShading(std::string_view name);
std::string_view shadingString(Shading shading);

// Which level of detail a model's primitives draw, and what is culled (issue 11; model/lod.h).
struct LodSettings {
    double maxPixelError = 1.0;  // each primitive: the coarsest level whose projected error is within this many pixels
    int level = -1;              // 0 and up: this level everywhere (a primitive with fewer draws its coarsest); 0 is full detail
    bool frustumCull = true;     // skip primitives whose bounding sphere lies outside the view frustum
    bool backFaceCull = true;    // cull back faces where the material is single-sided or the primitive is closed
    bool normalMaps = true;      // draw a level that has a baked normal map with it (LodLevel::normalMap)
    // A level drawn with its normal map shades like full detail; what is left
    // of its error is the geometry's, at silhouettes. It is chosen as if its
    // projected error were this many times smaller: on the bunny a mapped
    // level at 1.33 px is 44.4 dB from full detail and one at 2.38 px 40.2
    // dB, where plain levels at 0.45 and 1.15 px are 43.7 and 39.4 dB
    // (bench/results/lod.md, errors measured against the full surface). 2
    // measured no better on the engine (docs/open-problems.md).
    double mappedErrorScale = 1.5;
};

struct FrameSpec {
    int width = 512;
    int height = 512;
    CameraMatrices camera;
    Light light;
    // The request's material: replaces every material's coefficients. Empty:
    // each material's own (the house's are the paper's, Material's defaults).
    std::optional<Material> material;
    // The request's built-in texture on every textured primitive. Empty: each
    // material's own (a model's base texture; the house's brick).
    std::optional<TextureName> texture;
    // Which scene: an index into the renderer's models (Renderer's constructor order),
    int model = 0;
    // or, when set, this one (an uploaded model): the renderer uploads it on
    // first use and keeps it while it is among the most recently used.
    std::shared_ptr<const Model> stored;
    Shading shading = Shading::Phong;
    TextureFilter filter = TextureFilter::Trilinear;
    Antialiasing antialiasing = Antialiasing::Msaa;
    int msaaSamples = 0;                   // 0 or 1: none; 2 or 4 with Msaa and MsaaShader only
    glm::dvec3 background{0.1, 0.1, 0.15};
    LodSettings lod;
    // Render into RGBA32F (EXT_color_buffer_float) and read floats back, so a
    // test sees a NaN or Inf that an 8-bit target would hide. No MSAA.
    bool floatColor = false;
};

}  // namespace glserve
