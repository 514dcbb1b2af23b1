// The brick and wood textures of the paper's figures 4 and 5, generated deterministically.
#pragma once

#include "frame_spec.h"
#include "image.h"

namespace glserve {

// RGBA8, row 0 at t = 0 (GL's order); tiles seamlessly (GL_REPEAT).
// `None` is one white texel, so the material colors alone give the color.
Image makeTexture(TextureName name);

}  // namespace glserve
