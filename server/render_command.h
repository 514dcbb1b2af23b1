// `glserve render`: one frame from a JSON request file to a PNG file.
#pragma once

#include "cli.h"

namespace glserve {

// Returns the process exit code; throws on any failure (main prints it).
int runRenderCommand(const RenderCommand& command);

// `glserve texture`: the texture as the GL samples it, written top row first.
int runTextureCommand(const TextureCommand& command);

}  // namespace glserve
