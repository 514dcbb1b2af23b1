// One render request as a plain struct: what the HTTP body or query, or a CLI file, asked for.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "model/camera.h"
#include "model/frame_spec.h"
#include "model/model.h"
#include "codec/jpeg_codec.h"
#include "codec/png_codec.h"

namespace glserve {

// The deltas applied after `view`, in the order the page sends them.
struct ViewChange {
    double rotateDx = 0.0, rotateDy = 0.0;  // pixels; dx/10 degrees about the eye's Y, dy/10 about X
    double panDx = 0.0, panDy = 0.0;        // pixels
    double zoom = 0.0;                      // distance step; the paper's PgUp = -0.1, PgDn = +0.1
};

// PNG is the exact frame (the default); JPEG the cheap one for interaction.
enum class FrameFormat { Png, Jpeg };

struct RenderRequest {
    int width = 512;
    int height = 512;
    View view;
    ViewChange change;
    Light light;
    Material material;
    TextureName texture = TextureName::Brick;
    // The catalog name of the model (GET /models); "house" is the house.
    std::string model = "house";
    bool modelGiven = false;         // the request named it (POST /render's query may name it too, and must agree)
    // "texture": "model": the model's own (the house's own is brick). Without
    // a "texture", a model shows its own textures and the house brick.
    bool textureFromModel = false;
    bool textureGiven = false;
    bool materialGiven = false;      // a model's materials all take the request's coefficients
    bool distanceGiven = false;      // else a model's view is framed by its bounding sphere (the house's: 8)
    Shading shading = Shading::Phong;
    TextureFilter filter = TextureFilter::Trilinear;
    // The default, auto, is the cheapest method whose edge error is at most
    // MSAA 4's: gpaa for the house; for a model chosen per frame (Renderer::resolvedAntialiasing).
    int msaa = 0;                                    // samples; with `aa`, the choice's
    Antialiasing antialiasing = Antialiasing::Auto;  // `aa`; Msaa with `msaa` samples when only `msaa` is given
    glm::dvec3 background{0.1, 0.1, 0.15};
    LodSettings lod;                                 // `lod.max_pixel_error`, `lod.level` (-1: chosen by error)
    FrameFormat format = FrameFormat::Png;
    PngOptions png;
    JpegOptions jpeg;
};

// A field the client got wrong: `field` is its dotted path ("light.position[1]"), empty for the whole body.
struct RequestError : std::invalid_argument {
    RequestError(std::string message, std::string fieldPath)
        : std::invalid_argument(std::move(message)), field(std::move(fieldPath)) {}
    std::string field;
};

// The view of `model` after the request's deltas, clamped to it: what
// X-View returns. Without a view.distance a framed model (Model::framed) is
// framed by its bounding sphere; the house keeps the paper's 8. With a
// collision surface (Model::surface) the eye may come inside the bounding
// sphere but stops at the surface's near distance (model/view_collision.h);
// without one (the house) the bounding sphere stops it.
View resultingView(const RenderRequest& request, const Model& model);

// The frame to draw of `model`, the renderer's model `index`
// (FrameSpec::model), once the request's view has been resolved. With a
// collision surface, the near plane follows the eye's distance to it.
FrameSpec frameSpecFor(const RenderRequest& request, const View& view, const Model& model, int index);

}  // namespace glserve
