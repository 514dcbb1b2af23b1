// A headless EGL display and an OpenGL ES 3.0 context on it: the platform, nothing that draws.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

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
// EGL hands back the same handle for the same platform and device, and
// eglTerminate is not counted, so there is one owner per handle in the
// process: open() returns the live owner of a handle if there is one.
class EglDisplay {
public:
    static std::shared_ptr<EglDisplay> open(EglPlatform platform);
    // A second display on the same software renderer with a driver screen of
    // its own, or nullptr (first is not Mesa's surfaceless platform, or Mesa
    // lists no software device). llvmpipe rasterizes one scene at a time per
    // screen (its rast_mutex), so contexts on one display take turns; the
    // surfaceless platform and the software EGL device are two screens.
    static std::shared_ptr<EglDisplay> openSibling(const EglDisplay& first);
    ~EglDisplay();
    EglDisplay(const EglDisplay&) = delete;
    EglDisplay& operator=(const EglDisplay&) = delete;

    EGLDisplay handle() const { return display_; }
    EglPlatform platform() const { return platform_; }  // the one actually used, never Auto
    const std::string& description() const { return description_; }

private:
    static std::shared_ptr<EglDisplay> ownerOf(EGLDisplay display, EglPlatform used, const std::string& description);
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
    EGLContext handle() const { return context_.get(); }
    const std::string& glRenderer() const { return renderer_; }  // GL_RENDERER
    const std::string& glVersion() const { return version_; }    // GL_VERSION
    bool hasExtension(std::string_view name) const;

private:
    // Owns the EGLContext name alone, so that a constructor that throws after
    // eglCreateContext (makeCurrent refused) still destroys it.
    class Handle {
    public:
        Handle() = default;
        Handle(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
        ~Handle();
        Handle(Handle&& other) noexcept
            : display_(other.display_), context_(std::exchange(other.context_, EGL_NO_CONTEXT)) {}
        Handle& operator=(Handle&& other) noexcept {
            std::swap(display_, other.display_);
            std::swap(context_, other.context_);
            return *this;
        }
        Handle(const Handle&) = delete;
        Handle& operator=(const Handle&) = delete;
        EGLContext get() const { return context_; }

    private:
        EGLDisplay display_ = EGL_NO_DISPLAY;
        EGLContext context_ = EGL_NO_CONTEXT;
    };

    std::shared_ptr<EglDisplay> display_;  // declared first: outlives the context on it
    Handle context_;
    std::string renderer_, version_, extensions_;
};

// Testing only: the next EglContext fails in makeCurrent after eglCreateContext,
// as a driver refusing the new context would; a test then checks that the
// context it had created (lastCreatedEglContext) was destroyed.
void failNextEglMakeCurrentForTesting();
EGLContext lastCreatedEglContextForTesting();

// "EGL_BAD_ALLOC" and the like, for messages.
std::string eglErrorName(EGLint error);

}  // namespace glserve
