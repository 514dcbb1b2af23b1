#include "gl_context.h"

#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace glserve {
namespace {

constexpr const char* kInstallHint =
    "install libegl1 libegl-mesa0 libgl1-mesa-dri (Mesa llvmpipe), or pass --egl-platform device on a GPU machine";

bool hasToken(const char* list, std::string_view token) {
    if (!list) return false;
    std::string_view rest(list);
    while (!rest.empty()) {
        const auto space = rest.find(' ');
        if (rest.substr(0, space) == token) return true;
        if (space == std::string_view::npos) break;
        rest.remove_prefix(space + 1);
    }
    return false;
}

// One owner per EGLDisplay handle. The mutex also orders eglInitialize in
// open() against eglTerminate in ~EglDisplay, so that a handle being reopened
// while its last owner dies is never terminated under the new owner.
struct DisplayRegistry {
    struct Entry {
        std::weak_ptr<EglDisplay> owner;
        const EglDisplay* raw;  // which owner the entry is, even once `owner` expired
    };
    std::mutex mutex;
    std::map<EGLDisplay, Entry> owners;
};

DisplayRegistry& displayRegistry() {
    // Leaked on purpose: a display held by a static must find it alive at exit.
    static auto* registry = new DisplayRegistry;
    return *registry;
}

std::atomic<bool> failNextMakeCurrent{false};
std::atomic<EGLContext> lastCreatedContext{EGL_NO_CONTEXT};

template <typename Fn>
Fn loadProc(const char* name) {
    return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

EGLDisplay initialize(EGLDisplay display) {
    if (display == EGL_NO_DISPLAY) return EGL_NO_DISPLAY;
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) return EGL_NO_DISPLAY;
    return display;
}

// Which EGL devices openDevice takes.
enum class DeviceChoice { Gpu, Any, Software };

// EGL_EXT_platform_device: each device is a GPU (or Mesa's software device,
// which `Auto` skips so that the CPU path is always the surfaceless one).
EGLDisplay openDevice(DeviceChoice choice, std::string& description, std::string& why) {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasToken(clientExtensions, "EGL_EXT_platform_device")) {
        why = "EGL_EXT_platform_device is not available";
        return EGL_NO_DISPLAY;
    }
    auto queryDevices = loadProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryDeviceString = loadProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    auto getPlatformDisplay = loadProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!queryDevices || !queryDeviceString || !getPlatformDisplay) {
        why = "the EGL device functions cannot be loaded";
        return EGL_NO_DISPLAY;
    }
    EGLint count = 0;
    if (!queryDevices(0, nullptr, &count) || count <= 0) {
        why = "EGL lists no devices";
        return EGL_NO_DISPLAY;
    }
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    queryDevices(count, devices.data(), &count);
    why = "no usable EGL device";
    for (EGLint i = 0; i < count; ++i) {
        const char* extensions = queryDeviceString(devices[i], EGL_EXTENSIONS);
        const bool software = hasToken(extensions, "EGL_MESA_device_software");
        if (software && choice == DeviceChoice::Gpu) {
            why = "only Mesa's software device is listed (no GPU)";
            continue;
        }
        if (!software && choice == DeviceChoice::Software) continue;
        EGLDisplay display = initialize(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr));
        if (display == EGL_NO_DISPLAY) {
            why = "eglInitialize failed on device " + std::to_string(i) + ": " + eglErrorName(eglGetError());
            continue;
        }
        description = "EGL device " + std::to_string(i) + (software ? " (Mesa software)" : "");
        return display;
    }
    return EGL_NO_DISPLAY;
}

EGLDisplay openSurfaceless(std::string& description, std::string& why) {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasToken(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        why = "EGL_MESA_platform_surfaceless is not available";
        return EGL_NO_DISPLAY;
    }
    auto getPlatformDisplay = loadProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    EGLDisplay display = getPlatformDisplay
        ? initialize(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr))
        : EGL_NO_DISPLAY;
    if (display == EGL_NO_DISPLAY) {
        why = "eglInitialize failed: " + eglErrorName(eglGetError());
        return EGL_NO_DISPLAY;
    }
    description = "Mesa surfaceless";
    return display;
}

}  // namespace

std::optional<EglPlatform> parseEglPlatform(std::string_view name) {
    for (auto p : {EglPlatform::Auto, EglPlatform::Device, EglPlatform::Surfaceless})
        if (eglPlatformName(p) == name) return p;
    return std::nullopt;
}

std::string_view eglPlatformName(EglPlatform platform) {
    switch (platform) {
        case EglPlatform::Auto: return "auto";
        case EglPlatform::Device: return "device";
        case EglPlatform::Surfaceless: return "surfaceless";
    }
    return "auto";
}

std::string eglErrorName(EGLint error) {
    switch (error) {
#define GLSERVE_EGL_ERROR(e) \
    case e: return #e;
        GLSERVE_EGL_ERROR(EGL_SUCCESS)
        GLSERVE_EGL_ERROR(EGL_NOT_INITIALIZED)
        GLSERVE_EGL_ERROR(EGL_BAD_ACCESS)
        GLSERVE_EGL_ERROR(EGL_BAD_ALLOC)
        GLSERVE_EGL_ERROR(EGL_BAD_ATTRIBUTE)
        GLSERVE_EGL_ERROR(EGL_BAD_CONFIG)
        GLSERVE_EGL_ERROR(EGL_BAD_CONTEXT)
        GLSERVE_EGL_ERROR(EGL_BAD_CURRENT_SURFACE)
        GLSERVE_EGL_ERROR(EGL_BAD_DISPLAY)
        GLSERVE_EGL_ERROR(EGL_BAD_MATCH)
        GLSERVE_EGL_ERROR(EGL_BAD_NATIVE_PIXMAP)
        GLSERVE_EGL_ERROR(EGL_BAD_NATIVE_WINDOW)
        GLSERVE_EGL_ERROR(EGL_BAD_PARAMETER)
        GLSERVE_EGL_ERROR(EGL_BAD_SURFACE)
        GLSERVE_EGL_ERROR(EGL_CONTEXT_LOST)
#undef GLSERVE_EGL_ERROR
    }
    return "EGL error 0x" + std::to_string(error);
}

std::shared_ptr<EglDisplay> EglDisplay::open(EglPlatform platform) {
    DisplayRegistry& registry = displayRegistry();
    const std::lock_guard lock(registry.mutex);
    std::string description, deviceWhy, surfacelessWhy;
    EGLDisplay display = EGL_NO_DISPLAY;
    EglPlatform used = platform;
    if (platform != EglPlatform::Surfaceless) {
        // Device first: on a GPU machine it is the only headless path that
        // reaches the GPU; a forced `device` accepts Mesa's software device too.
        display = openDevice(platform == EglPlatform::Device ? DeviceChoice::Any : DeviceChoice::Gpu, description, deviceWhy);
        used = EglPlatform::Device;
    }
    if (display == EGL_NO_DISPLAY && platform != EglPlatform::Device) {
        display = openSurfaceless(description, surfacelessWhy);
        used = EglPlatform::Surfaceless;
    }
    if (display == EGL_NO_DISPLAY) {
        std::string reasons;
        if (!deviceWhy.empty()) reasons += "device: " + deviceWhy;
        if (!surfacelessWhy.empty()) reasons += (reasons.empty() ? "" : "; ") + std::string("surfaceless: ") + surfacelessWhy;
        throw GlContextError("EglDisplay::open(): no headless EGL display (" + reasons + "); " + kInstallHint);
    }
    return ownerOf(display, used, description);
}

std::shared_ptr<EglDisplay> EglDisplay::openSibling(const EglDisplay& first) {
    if (first.platform() != EglPlatform::Surfaceless) return nullptr;
    DisplayRegistry& registry = displayRegistry();
    const std::lock_guard lock(registry.mutex);
    std::string description, why;
    const EGLDisplay display = openDevice(DeviceChoice::Software, description, why);
    if (display == EGL_NO_DISPLAY || display == first.handle()) return nullptr;
    return ownerOf(display, EglPlatform::Device, description);
}

// Called with the registry's mutex held.
std::shared_ptr<EglDisplay> EglDisplay::ownerOf(EGLDisplay display, EglPlatform used, const std::string& description) {
    // eglInitialize of an initialized display is a no-op that returns the same
    // handle: hand out its live owner rather than a second one whose
    // destructor would terminate it under the first.
    auto& entry = displayRegistry().owners[display];
    if (auto live = entry.owner.lock()) return live;
    std::shared_ptr<EglDisplay> owner(new EglDisplay(display, used, description));
    entry = {owner, owner.get()};
    return owner;
}

EglDisplay::~EglDisplay() {
    DisplayRegistry& registry = displayRegistry();
    const std::lock_guard lock(registry.mutex);
    const auto it = registry.owners.find(display_);
    // A newer owner took over the handle while this one was dying: it is in use.
    if (it != registry.owners.end() && it->second.raw != this) return;
    if (it != registry.owners.end()) registry.owners.erase(it);
    eglTerminate(display_);
}

void failNextEglMakeCurrentForTesting() { failNextMakeCurrent = true; }
EGLContext lastCreatedEglContextForTesting() { return lastCreatedContext; }

EglContext::Handle::~Handle() {
    if (context_ == EGL_NO_CONTEXT) return;
    // A current context is only destroyed once released: release it first.
    if (eglGetCurrentContext() == context_)
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
}

EglContext::EglContext(std::shared_ptr<EglDisplay> display) : display_(std::move(display)) {
    const EGLDisplay dpy = display_->handle();
    const char* extensions = eglQueryString(dpy, EGL_EXTENSIONS);
    if (!hasToken(extensions, "EGL_KHR_surfaceless_context"))
        throw GlContextError("EglContext: the EGL display lacks EGL_KHR_surfaceless_context; " + std::string(kInstallHint));
    if (!hasToken(extensions, "EGL_KHR_no_config_context") && !hasToken(extensions, "EGL_MESA_configless_context"))
        throw GlContextError("EglContext: the EGL display lacks EGL_KHR_no_config_context");
    if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE)
        throw GlContextError("EglContext: cannot bind OpenGL ES: " + eglErrorName(eglGetError()));
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
    const EGLContext created = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (created == EGL_NO_CONTEXT)
        throw GlContextError("EglContext: cannot create an OpenGL ES 3.0 context: " + eglErrorName(eglGetError()));
    context_ = Handle(dpy, created);
    lastCreatedContext = created;
    if (failNextMakeCurrent.exchange(false))
        throw GlContextError("EglContext::makeCurrent(): failure injected for testing");
    makeCurrent();
    auto str = [](GLenum name) {
        const auto* s = reinterpret_cast<const char*>(glGetString(name));
        return std::string(s ? s : "");
    };
    renderer_ = str(GL_RENDERER);
    version_ = str(GL_VERSION);
    extensions_ = str(GL_EXTENSIONS);
}

EglContext::EglContext(EglContext&& other) noexcept
    : display_(std::move(other.display_)),
      context_(std::move(other.context_)),
      renderer_(std::move(other.renderer_)),
      version_(std::move(other.version_)),
      extensions_(std::move(other.extensions_)) {}

EglContext::~EglContext() = default;  // context_ goes before display_

void EglContext::makeCurrent() const {
    if (eglMakeCurrent(display_->handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, context_.get()) != EGL_TRUE)
        throw GlContextError("EglContext::makeCurrent(): " + eglErrorName(eglGetError()));
}

void EglContext::ensureCurrent() const {
    if (eglGetCurrentContext() != context_.get()) makeCurrent();
}

bool EglContext::hasExtension(std::string_view name) const { return hasToken(extensions_.c_str(), name); }

}  // namespace glserve
