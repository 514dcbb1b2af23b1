#include "scene_setup.h"

#include "log.h"
#include "model/paper_mesh.h"

namespace glserve {

Model loadHouse(const std::string& path, const ModelLimits& limits) {
    Model house = path.empty() ? builtinHouse() : loadPaperMesh(path, limits);
    house.name = "house";
    for (const auto& warning : house.warnings) logWarning(warning);
    logInfo("house: " + (path.empty() ? std::string("built in") : path) + ", " + std::to_string(house.vertexCount()) +
            " vertices, " + std::to_string(house.triangleCount()) + " triangles");
    return house;
}

std::shared_ptr<EglDisplay> openDisplay(EglPlatform platform) {
    auto display = EglDisplay::open(platform);
    logInfo("EGL: " + display->description() + " (platform " + std::string(eglPlatformName(display->platform())) + ")");
    return display;
}

}  // namespace glserve
