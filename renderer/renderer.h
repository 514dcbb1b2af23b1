// Renders a FrameSpec into an Image on one GL context; owns everything that context holds.
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/frame_spec.h"
#include "edge_pass.h"
#include "gl_context.h"
#include "builtin_textures.h"
#include "gpu_model.h"
#include "model/image.h"
#include "model/model.h"
#include "offscreen_target.h"
#include "post_program.h"
#include "shading_program.h"
#include "target_cache.h"

namespace glserve {

// A frame the renderer refuses before drawing (size or MSAA beyond the context's limits).
struct RenderError : std::invalid_argument {
    RenderError(const std::string& message, std::string fieldName)
        : std::invalid_argument(message), field(std::move(fieldName)) {}
    std::string field;  // the request field at fault: "width", "msaa", "aa" or "model"
};

struct RenderedFrame {
    Image image;                     // RGBA8 (empty for a float frame)
    std::vector<float> floatPixels;      // RGBA32F, rows top to bottom, when FrameSpec::floatColor
    // The same before the shader's clamp, where NaN and Inf show: written only by programs with an
    // output at location 1 (testing/shader_variants.h's tap); undefined with the built-in shaders.
    std::vector<float> unclampedPixels;
    double drawMs = 0.0;      // clear + draw, until the GPU finished
    double resolveMs = 0.0;   // the MSAA resolve or SSAA downsample blit, or the post pass (shader resolve, FXAA), until the GPU finished
    int samples = 1;          // samples a pixel as drawn: MSAA's as GL allocated them (llvmpipe may give 4 for 2), 4 for SSAA 2x2
    AntialiasingChoice antialiasing;  // the method drawn (Auto resolved: gpaa, SSAA 2x2 or MSAA 4), with the samples GL gave
    double readbackMs = 0.0;  // glReadPixels alone (+ the row flip of a float frame)
    double uploadMs = 0.0;    // uploading FrameSpec::stored to this context first (0: it was resident)
    DrawStats draw;           // levels and triangles drawn, primitives culled
};

// aa "auto"'s rule for a model, per frame: gpaa where the levels the frame
// selects have at most kGpaaSeamsPerPixel seams (feature edges that are not
// smooth: creases, material and texture seams, boundaries) and at most
// kGpaaTrianglesPerPixel triangles a pixel of the model's bounding disc; else
// SSAA 2x2 where they have at least kSsaaTrianglesPerPixel triangles a pixel
// (and twice the frame fits the GL's largest side), else MSAA 4. gpaa's lines
// blend across every seam they find, but a faceted or CAD surface has seams
// closer than a pixel, and a far, dense mesh detail thinner than one, which
// one sample a pixel cannot see: there MSAA 4's edge error is lower
// (AutoAntialiasingGLTest: the engine, faceted STL, PLY and 3DS samples at
// 0.02 to 5 seams a pixel, gpaa 1.5 to 2.6 times MSAA 4's; the bunny, the box
// and a sphere under 0.003, gpaa at or below MSAA 4's). Between SSAA 2x2 and
// MSAA 4 it is cost: llvmpipe's MSAA grows with the triangles' edges it
// rasterizes per sample, SSAA with the pixels it shades four times. Measured
// at 256x256 over 13 views: at 0.1 to 17 triangles a pixel (the engine, the
// bunny, the horse, the Wuson PLY) SSAA 2x2 drew in 0.5-0.95 of MSAA 4's time
// (the engine 13-20 against 19-28 ms), at 0.02 to 0.05 (the spider, the STL)
// within 5% of it either way, at almost none (the box) 2.4 times it; its edge
// error was at or below MSAA 4's on all but the engine (median 7.32 against
// 6.98/255, where MSAA 4's rotated grid resolves near-axis CAD edges better).
constexpr double kGpaaSeamsPerPixel = 0.003;
constexpr double kGpaaTrianglesPerPixel = 4.0;
constexpr double kSsaaTrianglesPerPixel = 0.1;

class Renderer {
public:
    // Makes its own context current on the calling thread, which must be the
    // only thread that uses it; uploads `models` once for this context
    // (FrameSpec::model indexes them; at least one), compiles the programs
    // from `shaders` and renders the warm-up frames.
    Renderer(std::shared_ptr<EglDisplay> display, const std::vector<const Model*>& models,
             const ShaderSources& shaders = ShaderSources::builtin());
    // Makes its own context current before its GL objects are deleted (GL
    // deletes names on whatever context is current: another renderer's, else),
    // then gives the thread back the context that was current before.
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // `reuse`: a spent frame's image, whose buffer the readback fills if the size matches.
    RenderedFrame render(const FrameSpec& frame, Image reuse = {});
    // What Antialiasing::Auto draws for `frame` (any other choice is itself):
    // gpaa for a model that asks for it (the house), else by the rule of
    // kGpaaSeamsPerPixel, gpaa, SSAA 2x2 or MSAA 4. Uploads the model to this context
    // if it is not resident (its time: `uploadMs`).
    AntialiasingChoice resolvedAntialiasing(const FrameSpec& frame, double* uploadMs = nullptr);
    // What the frame's level of detail will draw, before drawing (GpuModel::estimate).
    DrawEstimate estimate(const FrameSpec& frame, double* uploadMs = nullptr);

    const EglContext& context() const { return context_; }
    int maxSamples() const { return maxSamples_; }
    // Whether Antialiasing::MsaaShader works here (GLES 3.1: multisampled textures).
    bool shaderResolve() const { return msaaResolve_.has_value(); }
    int maxSide() const { return maxSide_; }
    // Whether SSAA 2x2 can draw a frame this size: twice each side within maxSide().
    bool ssaaFits(int width, int height) const { return 2 * width <= maxSide_ && 2 * height <= maxSide_; }
    // The most feature edges a gpaa frame draws (EdgeLines::maxLines); past it the frame stays aliased.
    void setMaxEdgeLines(std::size_t lines) { edgeScratch_.maxLines = lines; }
    // Render targets allocated so far: switching between cached shapes adds none.
    long targetAllocations() const { return targets_.allocations(); }
    // The most GPU bytes (Model::gpuBytes) the stored models resident here may
    // hold together; the least recently drawn leave first, the one a frame
    // draws never does (a model larger than the budget stays alone).
    void setResidentBudget(std::uint64_t bytes) { residentBudget_ = bytes; }
    std::size_t residentModels() const { return resident_.size(); }
    std::uint64_t residentBytes() const { return residentBytes_; }

private:
    RenderedFrame renderResolved(const FrameSpec& frame, Image reuse);
    // The frame's model here: models_[frame.model], or frame.stored made resident (timed in `uploadMs`).
    const GpuModel& modelFor(const FrameSpec& frame, double* uploadMs = nullptr);
    // The same after checking the frame and making this context current (for callers outside a render).
    const GpuModel& checkedModelFor(const FrameSpec& frame, double* uploadMs);
    void validate(const FrameSpec& frame) const;
    OffscreenTarget& targetFor(const FrameSpec& frame);

    // The context current when destruction began; restored last, after
    // context_ is gone (declared first, so destroyed last).
    struct RestoreCurrent {
        EGLDisplay display = EGL_NO_DISPLAY;
        EGLSurface draw = EGL_NO_SURFACE, read = EGL_NO_SURFACE;
        EGLContext context = EGL_NO_CONTEXT;
        ~RestoreCurrent();
    };
    RestoreCurrent restore_;
    EglContext context_;
    ShadingProgram phong_, gouraud_;
    ShadingProgram phongMapped_;  // Phong with a level's normal map (NormalSource::Mapped)
    ShadingProgram phongMasked_, gouraudMasked_;  // for alpha-tested materials (AlphaTest::Mask)
    // The twins of phong_, phongMapped_ and gouraud_ for primitives drawn white (BaseTexture::White).
    ShadingProgram phongWhite_, phongMappedWhite_, gouraudWhite_;
    PostProgram fxaa_;
    std::optional<PostProgram> msaaResolve_;  // GLES 3.1 and up
    EdgePass edgePass_;
    EdgeLines edgeScratch_;  // the frame's feature edges for the edge pass (capacity kept up to a point)
    BuiltinTextures builtins_;
    std::vector<GpuModel> models_;
    struct Resident {
        // Not held: once whoever owns the model lets it go, its copy here goes
        // too (at the next lookup), so that CPU copies are bounded by their
        // owner's budget alone. While it has not expired, `key` is its address.
        std::weak_ptr<const Model> model;
        const Model* key = nullptr;
        GpuModel gpu;
        std::uint64_t bytes = 0;
    };
    std::list<Resident> resident_;  // most recently drawn first
    std::uint64_t residentBytes_ = 0;
    std::uint64_t residentBudget_ = 1ull << 30;
    TargetCache targets_;  // by size, samples, format and method: a quality switch reallocates nothing
    int maxSamples_ = 0, maxSide_ = 0;
    int maxTextureSamples_ = 0;  // GL_MAX_COLOR_TEXTURE_SAMPLES, 0 below GLES 3.1
};

}  // namespace glserve
