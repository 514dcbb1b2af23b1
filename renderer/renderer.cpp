#include "renderer.h"

#include <GLES3/gl31.h>  // GL_MAX_COLOR_TEXTURE_SAMPLES

#include <algorithm>
#include <chrono>
#include <cstdio>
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

// "OpenGL ES 3.2 Mesa 22.3.6" -> true for 3.1 and up: multisampled textures and GLSL ES 3.10.
bool atLeastGles31(const std::string& version) {
    int major = 0, minor = 0;
    if (std::sscanf(version.c_str(), "OpenGL ES %d.%d", &major, &minor) != 2) return false;
    return major > 3 || (major == 3 && minor >= 1);
}

// Edge points whose buffer a renderer keeps between frames (up to 4 times this, 3 MiB): the house and a
// model's silhouette fit.
constexpr std::size_t kKeptEdgePoints = 65'536;

std::string aaName(const FrameSpec& frame) {
    const std::string_view name = antialiasingName({frame.antialiasing, frame.msaaSamples});
    return name.empty() ? "msaa " + std::to_string(frame.msaaSamples) : std::string(name);
}

}  // namespace

Renderer::Renderer(std::shared_ptr<EglDisplay> display, const std::vector<const Model*>& models,
                   const ShaderSources& shaders)
    : context_(std::move(display)), phong_(Shading::Phong, shaders), gouraud_(Shading::Gouraud, shaders),
      phongMapped_(Shading::Phong, shaders, NormalSource::Mapped),
      phongMasked_(Shading::Phong, shaders, NormalSource::Interpolated, AlphaTest::Mask),
      gouraudMasked_(Shading::Gouraud, shaders, NormalSource::Interpolated, AlphaTest::Mask),
      phongWhite_(Shading::Phong, shaders, NormalSource::Interpolated, AlphaTest::Off, BaseTexture::White),
      phongMappedWhite_(Shading::Phong, shaders, NormalSource::Mapped, AlphaTest::Off, BaseTexture::White),
      gouraudWhite_(Shading::Gouraud, shaders, NormalSource::Interpolated, AlphaTest::Off, BaseTexture::White),
      fxaa_(PostProgram::Pass::Fxaa),
      builtins_(context_.hasExtension("GL_OES_texture_float_linear")) {
    if (models.empty()) throw RenderError("a renderer needs at least one model to draw", "model");
    models_.reserve(models.size());
    for (const Model* model : models) models_.emplace_back(*model, context_.hasExtension("GL_OES_texture_float_linear"));
    maxSamples_ = glInteger(GL_MAX_SAMPLES);
    maxSide_ = std::min(glInteger(GL_MAX_RENDERBUFFER_SIZE), glInteger(GL_MAX_VIEWPORT_DIMS));
    if (atLeastGles31(context_.glVersion())) {
        msaaResolve_.emplace(PostProgram::Pass::MsaaResolve);
        maxTextureSamples_ = glInteger(GL_MAX_COLOR_TEXTURE_SAMPLES);
    }
    // Warm-up: the first draw JITs the shaders (100-150 ms on llvmpipe), and
    // the first frame of a shape allocates its target (about 40 ms with MSAA):
    // pay both now for the default frame, with and without MSAA, not in a request.
    FrameSpec warmUp;
    warmUp.camera = cameraMatrices(View{}, models.front()->bounds, 1.0);
    // The page's drag frames (none), the house's default and rest frames
    // (auto: gpaa), then SSAA 2x2 and MSAA 4 (auto for other models; MSAA 4 is also what `msaa` gives).
    for (const AntialiasingChoice aa : {AntialiasingChoice{Antialiasing::Msaa, 0}, AntialiasingChoice{Antialiasing::Gpaa, 0},
                                        AntialiasingChoice{Antialiasing::Ssaa2, 0},
                                        AntialiasingChoice{Antialiasing::Msaa, std::min(4, maxSamples_)}}) {
        if (aa.method == Antialiasing::Ssaa2 && !ssaaFits(warmUp.width, warmUp.height)) continue;
        warmUp.antialiasing = aa.method;
        warmUp.msaaSamples = aa.msaaSamples;
        render(warmUp);
        // The white twin (BaseTexture::White), an untextured model's program,
        // at each method too: llvmpipe compiles a shader per sample count.
        warmUp.texture = TextureName::None;
        render(warmUp);
        warmUp.texture.reset();
    }
    warmUp.shading = Shading::Gouraud;
    render(warmUp);
    warmUp.texture = TextureName::None;
    render(warmUp);
    warmUp.texture.reset();
    // The normal-mapped program's first draw JITs it too: one mapped level,
    // once as the model draws it and once white (the same program where the
    // model has no texture coordinates).
    for (std::size_t i = 0; i < models_.size(); ++i) {
        const int level = models_[i].coarsestMappedLevel();
        if (level < 0) continue;
        FrameSpec mapped;
        mapped.model = static_cast<int>(i);
        mapped.lod.level = level;
        mapped.lod.frustumCull = false;  // the first model's camera: this one may lie outside its view
        mapped.camera = warmUp.camera;
        render(mapped);
        mapped.texture = TextureName::None;
        render(mapped);
        break;
    }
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
    if (frame.floatColor) {
        // Float frames (tests) are never anti-aliased: nothing more to check.
    } else if (frame.antialiasing == Antialiasing::Msaa) {
        if (frame.msaaSamples > maxSamples_)
            throw RenderError("msaa " + std::to_string(frame.msaaSamples) + " exceeds this GL's maximum of " +
                                  std::to_string(maxSamples_),
                              "msaa");
    } else if (frame.antialiasing == Antialiasing::MsaaShader) {
        if (!msaaResolve_)
            throw RenderError("aa " + aaName(frame) + " needs OpenGL ES 3.1 (multisampled textures); this GL is " +
                                  context_.glVersion() + ": use msaa2 or msaa4",
                              "aa");
        if (frame.msaaSamples < 2 || frame.msaaSamples > std::min(maxSamples_, maxTextureSamples_))
            throw RenderError("aa " + aaName(frame) + ": a shader resolve takes 2 to " +
                                  std::to_string(std::min(maxSamples_, maxTextureSamples_)) + " samples here, not " +
                                  std::to_string(frame.msaaSamples),
                              "aa");
    } else {
        if (frame.msaaSamples > 1)
            throw RenderError("aa " + aaName(frame) + " draws one sample a pixel; it takes no msaa samples", "aa");
        if (frame.antialiasing == Antialiasing::Ssaa2 && !ssaaFits(frame.width, frame.height))
            throw RenderError("aa ssaa2 draws " + std::to_string(2 * frame.width) + "x" + std::to_string(2 * frame.height) +
                                  ", beyond this GL's " + std::to_string(maxSide_) + " per side; ask for a smaller frame",
                              "width");
    }
    if (!frame.stored && (frame.model < 0 || frame.model >= static_cast<int>(models_.size())))
        throw RenderError("model " + std::to_string(frame.model) + " is not loaded (" + std::to_string(models_.size()) +
                          " models)",
                          "model");
    if (frame.floatColor && !context_.hasExtension("GL_EXT_color_buffer_float"))
        throw RenderError("float frames need GL_EXT_color_buffer_float, which this GL lacks", "floatColor");
}

const GpuModel& Renderer::modelFor(const FrameSpec& frame, double* uploadMs) {
    if (!frame.stored) return models_[static_cast<std::size_t>(frame.model)];
    for (auto it = resident_.begin(); it != resident_.end();) {
        if (it->model.expired()) {
            residentBytes_ -= it->bytes;
            it = resident_.erase(it);
            continue;
        }
        if (it->key == frame.stored.get()) {
            resident_.splice(resident_.begin(), resident_, it);
            return resident_.front().gpu;
        }
        ++it;
    }
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t bytes = frame.stored->gpuBytes();
    // Room first: GL frees the names at once, so the budget holds at every moment.
    while (!resident_.empty() && residentBytes_ + bytes > residentBudget_) {
        residentBytes_ -= resident_.back().bytes;
        resident_.pop_back();
    }
    resident_.push_front(Resident{frame.stored, frame.stored.get(),
                                  GpuModel(*frame.stored, context_.hasExtension("GL_OES_texture_float_linear")), bytes});
    residentBytes_ += bytes;
    if (uploadMs) *uploadMs = millisecondsSince(start);
    return resident_.front().gpu;
}

OffscreenTarget& Renderer::targetFor(const FrameSpec& frame) {
    const Antialiasing method = frame.floatColor ? Antialiasing::Msaa : frame.antialiasing;
    const bool multisampled = method == Antialiasing::Msaa || method == Antialiasing::MsaaShader;
    const int samples = multisampled && frame.msaaSamples > 1 && !frame.floatColor ? frame.msaaSamples : 0;
    return targets_.acquire(frame.width, frame.height, samples, frame.floatColor, method);
}

const GpuModel& Renderer::checkedModelFor(const FrameSpec& frame, double* uploadMs) {
    validate(frame);
    context_.ensureCurrent();
    return modelFor(frame, uploadMs);
}

DrawEstimate Renderer::estimate(const FrameSpec& frame, double* uploadMs) {
    return checkedModelFor(frame, uploadMs).estimate(frame, frame.shading == Shading::Phong);
}

AntialiasingChoice Renderer::resolvedAntialiasing(const FrameSpec& frame, double* uploadMs) {
    if (frame.antialiasing != Antialiasing::Auto) return {frame.antialiasing, frame.msaaSamples};
    const GpuModel& model = checkedModelFor(frame, uploadMs);
    if (model.autoGpaa()) return {Antialiasing::Gpaa, 0};
    const DrawEstimate e = model.estimate(frame, frame.shading == Shading::Phong);
    if (double(e.seams) <= kGpaaSeamsPerPixel * e.pixels && double(e.triangles) <= kGpaaTrianglesPerPixel * e.pixels)
        return {Antialiasing::Gpaa, 0};
    if (ssaaFits(frame.width, frame.height) && double(e.triangles) >= kSsaaTrianglesPerPixel * e.pixels) return {Antialiasing::Ssaa2, 0};
    return {Antialiasing::Msaa, std::min(4, maxSamples_)};
}

RenderedFrame Renderer::render(const FrameSpec& frame, Image reuse) {
    if (frame.antialiasing != Antialiasing::Auto || frame.floatColor) return renderResolved(frame, std::move(reuse));
    FrameSpec resolved = frame;
    double uploadMs = 0.0;
    const AntialiasingChoice aa = resolvedAntialiasing(frame, &uploadMs);
    resolved.antialiasing = aa.method;
    resolved.msaaSamples = aa.msaaSamples;
    RenderedFrame out = renderResolved(resolved, std::move(reuse));
    // Paid while choosing (the draw found the model resident): counted as the draw's, as an upload
    // inside it is, so that the frame's time less its upload stays the drawing alone.
    out.uploadMs += uploadMs;
    out.drawMs += uploadMs;
    return out;
}

RenderedFrame Renderer::renderResolved(const FrameSpec& frame, Image reuse) {
    validate(frame);
    context_.ensureCurrent();
    const auto start = std::chrono::steady_clock::now();
    OffscreenTarget& target = targetFor(frame);
    target.bindForDrawing();
    glClearColor(float(frame.background.r), float(frame.background.g), float(frame.background.b), 1.0f);
    glClearDepthf(1.0f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // GpuModel enables it where no back face can show
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const ShadingProgram& program = frame.shading == Shading::Phong ? phong_ : gouraud_;
    program.use(frame);
    RenderedFrame out;
    const bool edgePass = target.method() == Antialiasing::Gpaa;
    edgeScratch_.clear();
    const bool phong = frame.shading == Shading::Phong;
    const DrawPrograms programs{program, phong ? &phongMapped_ : nullptr, phong ? &phongMasked_ : &gouraudMasked_,
                                phong ? &phongWhite_ : &gouraudWhite_, phong ? &phongMappedWhite_ : nullptr};
    out.draw = modelFor(frame, &out.uploadMs).draw(programs, frame, builtins_, edgePass ? &edgeScratch_ : nullptr);
    glFinish();
    gl::checkError("Renderer::render()");

    out.image = std::move(reuse);
    out.drawMs = millisecondsSince(start);
    // Finished on its own, so that readback times glReadPixels alone: on
    // llvmpipe the blit is most of an MSAA frame's cost beyond drawing.
    const auto resolveStart = std::chrono::steady_clock::now();
    switch (target.method()) {
        case Antialiasing::Msaa: target.resolve(); break;
        case Antialiasing::MsaaShader:
            target.bindForPostPass();
            msaaResolve_->draw(target.actualSamples(), frame.width, frame.height);
            break;
        case Antialiasing::Fxaa:
            target.bindForPostPass();
            fxaa_.draw(0, frame.width, frame.height);
            break;
        case Antialiasing::Ssaa2: target.downsample(); break;
        case Antialiasing::Gpaa:
            target.bindForEdgePass();
            if (edgeScratch_.overflowed) {
                out.draw.edgeLinesOverflowed = true;  // the frame stays as drawn, aliased, and says so
                edgeScratch_.clear();
            }
            out.draw.edgePass = true;
            out.draw.edgeLines = edgeScratch_.lines();
            edgePass_.draw(edgeScratch_.points, frame.camera, frame.width, frame.height);
            // A frame of many edges leaves no large buffer behind for the next ones.
            if (edgeScratch_.points.capacity() > 4 * kKeptEdgePoints) edgeScratch_.points = {};
            break;
        case Antialiasing::Auto:  // render() resolves it before drawing; a target never has it
            throw gl::GlError("Renderer: an unresolved aa auto reached the resolve step");
    }
    glFinish();
    gl::checkError("Renderer::render(): resolving");
    out.resolveMs = millisecondsSince(resolveStart);
    out.samples = target.method() == Antialiasing::Ssaa2 ? 4 : std::max(target.actualSamples(), 1);
    // The samples GL allocated, not those asked (llvmpipe gives 4 for 2): what the frame was drawn with.
    out.antialiasing = {target.method(), target.samples() > 1 ? target.actualSamples() : target.samples()};
    const auto readStart = std::chrono::steady_clock::now();
    if (frame.floatColor)
        target.readPixels(out.floatPixels, out.unclampedPixels);
    else
        target.readPixels(out.image);
    out.readbackMs = millisecondsSince(readStart);
    return out;
}

}  // namespace glserve
