// Start-up shared by `render` and `serve`: the EGL display and the mesh, with their log lines.
#pragma once

#include <memory>
#include <string>

#include "renderer/gl_context.h"
#include "model/mesh.h"

namespace glserve {

// The built-in house, or the file at `path` if non-empty; logs the loader's warnings.
Mesh loadSceneMesh(const std::string& path);
// Opens the display and logs which platform it is.
std::shared_ptr<EglDisplay> openDisplay(EglPlatform platform);

}  // namespace glserve
