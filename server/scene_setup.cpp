#include "scene_setup.h"

#include "log.h"

namespace glserve {

Mesh loadSceneMesh(const std::string& path) {
    Mesh mesh = path.empty() ? builtinHouse() : loadMeshFile(path);
    for (const auto& warning : mesh.warnings) logWarning(warning);
    logInfo("mesh: " + (path.empty() ? std::string("built-in house") : path) + ", " +
            std::to_string(mesh.vertices.size()) + " vertices, " + std::to_string(mesh.indices.size() / 3) +
            " triangles");
    return mesh;
}

std::shared_ptr<EglDisplay> openDisplay(EglPlatform platform) {
    auto display = EglDisplay::open(platform);
    logInfo("EGL: " + display->description() + " (platform " + std::string(eglPlatformName(display->platform())) + ")");
    return display;
}

}  // namespace glserve
