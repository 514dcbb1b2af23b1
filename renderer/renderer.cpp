#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace glserve {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

GLint glInteger(GLenum name) {
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

}  // namespace

Renderer::Renderer(std::shared_ptr<EglDisplay> display, const Mesh& mesh, std::string_view testShaderDefines)
    : Renderer(std::move(display), mesh, {}, testShaderDefines) {}

Renderer::Renderer(std::shared_ptr<EglDisplay> display, const Mesh& mesh, const std::vector<const Model*>& models,
                   std::string_view testShaderDefines)
    : context_(std::move(display)), phong_(Shading::Phong, testShaderDefines),
      gouraud_(Shading::Gouraud, testShaderDefines),
      scene_(mesh, context_.hasExtension("GL_OES_texture_float_linear")) {
    models_.reserve(models.size());
    for (const Model* model : models) models_.emplace_back(*model, context_.hasExtension("GL_OES_texture_float_linear"));
    maxSamples_ = glInteger(GL_MAX_SAMPLES);
    maxSide_ = std::min(glInteger(GL_MAX_RENDERBUFFER_SIZE), glInteger(GL_MAX_VIEWPORT_DIMS));
    // Warm-up: the first draw JITs the shaders (100-150 ms on llvmpipe), and
    // the first frame of a shape allocates its target (about 40 ms with MSAA):
    // pay both now for the default frame, with and without MSAA, not in a request.
    FrameSpec warmUp;
    warmUp.camera = cameraMatrices(View{}, mesh.bounds, 1.0);
    for (const int samples : {0, 4}) {  // the page's drag and rest frames, the request's default
        warmUp.msaaSamples = std::min(samples, maxSamples_);
        render(warmUp);
    }
    warmUp.shading = Shading::Gouraud;
    render(warmUp);
}

Renderer::~Renderer() {
    restore_ = {eglGetCurrentDisplay(), eglGetCurrentSurface(EGL_DRAW), eglGetCurrentSurface(EGL_READ),
                eglGetCurrentContext()};
    if (restore_.context == context_.handle()) restore_.context = EGL_NO_CONTEXT;  // it dies with us
    try {
        context_.ensureCurrent();
    } catch (const GlContextError&) {
        // Ours cannot be made current: release the thread's context, so that the
        // deletes below are no-ops rather than deletes of another context's
        // names; destroying our context frees our objects anyway.
        eglMakeCurrent(context_.display().handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
}

Renderer::RestoreCurrent::~RestoreCurrent() {
    // By now the renderer's own context is destroyed (and was released first).
    if (context != EGL_NO_CONTEXT && eglGetCurrentContext() != context)
        eglMakeCurrent(display, draw, read, context);
}

void Renderer::validate(const FrameSpec& frame) const {
    if (frame.width < 1 || frame.height < 1 || frame.width > maxSide_ || frame.height > maxSide_)
        throw RenderError("frame size " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                          " is outside 1.." + std::to_string(maxSide_) + " per side",
                          "width");
    if (frame.msaaSamples > maxSamples_)
        throw RenderError("msaa " + std::to_string(frame.msaaSamples) + " exceeds this GL's maximum of " +
                          std::to_string(maxSamples_),
                          "msaa");
    if (frame.model < -1 || frame.model >= static_cast<int>(models_.size()))
        throw RenderError("model " + std::to_string(frame.model) + " is not loaded (" + std::to_string(models_.size()) +
                          " models)",
                          "model");
    if (frame.floatColor && !context_.hasExtension("GL_EXT_color_buffer_float"))
        throw RenderError("float frames need GL_EXT_color_buffer_float, which this GL lacks", "floatColor");
}

OffscreenTarget& Renderer::targetFor(const FrameSpec& frame) {
    const int samples = frame.msaaSamples > 1 && !frame.floatColor ? frame.msaaSamples : 0;
    return targets_.acquire(frame.width, frame.height, samples, frame.floatColor);
}

RenderedFrame Renderer::render(const FrameSpec& frame, Image reuse) {
    validate(frame);
    context_.ensureCurrent();
    const auto start = std::chrono::steady_clock::now();
    OffscreenTarget& target = targetFor(frame);
    target.bindForDrawing();
    glClearColor(float(frame.background.r), float(frame.background.g), float(frame.background.b), 1.0f);
    glClearDepthf(1.0f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // the house is open at the bottom: its inside shows
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const ShadingProgram& program = frame.shading == Shading::Phong ? phong_ : gouraud_;
    program.use(frame);
    if (frame.model < 0)
        scene_.draw(frame.texture, frame.filter);
    else
        models_[static_cast<std::size_t>(frame.model)].draw(program, frame, scene_);
    glFinish();
    gl::checkError("Renderer::render()");

    RenderedFrame out;
    out.image = std::move(reuse);
    out.drawMs = millisecondsSince(start);
    // Finished on its own, so that readback times glReadPixels alone: on
    // llvmpipe the blit is most of an MSAA frame's cost beyond drawing.
    const auto resolveStart = std::chrono::steady_clock::now();
    target.resolve();
    glFinish();
    out.resolveMs = millisecondsSince(resolveStart);
    const auto readStart = std::chrono::steady_clock::now();
    if (frame.floatColor)
        target.readPixels(out.floatPixels, out.unclampedPixels);
    else
        target.readPixels(out.image);
    out.readbackMs = millisecondsSince(readStart);
    return out;
}

}  // namespace glserve
