// A headless EGL display and an OpenGL ES 3.0 context on it: the platform, nothing that draws.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <EGL/egl.h>

namespace glserve {

// Auto: a GPU through EGL_EXT_platform_device if there is one, else Mesa's
// surfaceless platform (llvmpipe). The others force one path.
enum class EglPlatform { Auto, Device, Surfaceless };
std::optional<EglPlatform> parseEglPlatform(std::string_view name);
std::string_view eglPlatformName(EglPlatform platform);

struct GlContextError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// An initialized EGLDisplay, shared by every context made on it; terminated with the last.
class EglDisplay {
public:
    static std::shared_ptr<EglDisplay> open(EglPlatform platform);
    ~EglDisplay();
    EglDisplay(const EglDisplay&) = delete;
    EglDisplay& operator=(const EglDisplay&) = delete;

    EGLDisplay handle() const { return display_; }
    EglPlatform platform() const { return platform_; }  // the one actually used, never Auto
    const std::string& description() const { return description_; }

private:
    EglDisplay(EGLDisplay display, EglPlatform platform, std::string description)
        : display_(display), platform_(platform), description_(std::move(description)) {}
    EGLDisplay display_;
    EglPlatform platform_;
    std::string description_;
};

// A configless, surfaceless OpenGL ES 3.0 context; current on the thread that made it.
class EglContext {
public:
    explicit EglContext(std::shared_ptr<EglDisplay> display);
    ~EglContext();
    EglContext(EglContext&& other) noexcept;
    EglContext& operator=(EglContext&&) = delete;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    void makeCurrent() const;
    // Makes it current unless it already is (another context on this thread may have taken over).
    void ensureCurrent() const;
    const EglDisplay& display() const { return *display_; }
    const std::string& glRenderer() const { return renderer_; }  // GL_RENDERER
    const std::string& glVersion() const { return version_; }    // GL_VERSION
    bool hasExtension(std::string_view name) const;

private:
    std::shared_ptr<EglDisplay> display_;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string renderer_, version_, extensions_;
};

// "EGL_BAD_ALLOC" and the like, for messages.
std::string eglErrorName(EGLint error);

}  // namespace glserve
