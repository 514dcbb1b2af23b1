// Start-up shared by `render` and `serve`: the EGL display and the house, with their log lines.
#pragma once

#include <memory>
#include <string>

#include "renderer/gl_context.h"
#include "model/model.h"

namespace glserve {

// The built-in house, or the paper-format mesh at `path` if non-empty, within
// `limits`; logs the loader's warnings. Throws MeshError.
Model loadHouse(const std::string& path, const ModelLimits& limits);
// Opens the display and logs which platform it is.
std::shared_ptr<EglDisplay> openDisplay(EglPlatform platform);

}  // namespace glserve
