// The brick and wood textures of the paper's figures 4 and 5, generated deterministically.
#pragma once

#include <vector>

#include "frame_spec.h"
#include "image.h"
#include "mip_chain.h"

namespace glserve {

// RGBA8, row 0 at t = 0 (GL's order); tiles seamlessly (GL_REPEAT).
// `None` is one white texel, so the material colors alone give the color.
Image makeTexture(TextureName name);

// The mip chain of makeTexture(name), built once per process: what every GL
// context uploads and what the reference renderer samples, the same levels.
const std::vector<TextureLevel>& builtinTextureLevels(TextureName name);

}  // namespace glserve
