// Renders a FrameSpec into an Image on one GL context; owns everything that context holds.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/frame_spec.h"
#include "gl_context.h"
#include "gpu_scene.h"
#include "model/image.h"
#include "model/mesh.h"
#include "offscreen_target.h"
#include "shading_program.h"

namespace glserve {

// A frame the renderer refuses before drawing (size or MSAA beyond the context's limits).
struct RenderError : std::invalid_argument {
    RenderError(const std::string& message, std::string fieldName)
        : std::invalid_argument(message), field(std::move(fieldName)) {}
    std::string field;  // the FrameSpec field at fault: "width" or "msaa"
};

struct RenderedFrame {
    Image image;                     // RGBA8 (empty for a float frame)
    std::vector<float> floatPixels;  // RGBA32F, rows top to bottom, when FrameSpec::floatColor
    double drawMs = 0.0;      // clear + draw, until the GPU finished
    double resolveMs = 0.0;   // the MSAA resolve blit, until the GPU finished (0 without MSAA)
    double readbackMs = 0.0;  // glReadPixels alone (+ the row flip of a float frame)
};

class Renderer {
public:
    // Makes its own context current on the calling thread, which must be the
    // only thread that uses it; compiles, uploads and renders one warm-up frame.
    Renderer(std::shared_ptr<EglDisplay> display, const Mesh& mesh);

    // `reuse`: a spent frame's image, whose buffer the readback fills if the size matches.
    RenderedFrame render(const FrameSpec& frame, Image reuse = {});

    const EglContext& context() const { return context_; }
    int maxSamples() const { return maxSamples_; }
    int maxSide() const { return maxSide_; }

private:
    void validate(const FrameSpec& frame) const;
    OffscreenTarget& targetFor(const FrameSpec& frame);

    EglContext context_;
    ShadingProgram phong_, gouraud_;
    GpuScene scene_;
    std::optional<OffscreenTarget> target_;  // reused while size and samples repeat
    int maxSamples_ = 0, maxSide_ = 0;
};

}  // namespace glserve
