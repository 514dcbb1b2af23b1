// Variants of the lighting shaders that only tests draw with: a guard removed, the colour before the clamp tapped.
#pragma once

#include "renderer/shading_program.h"

namespace glserve {

// The sources with an output at location 1 that holds each fragment's colour
// before the final clamp, so that a float frame (FrameSpec::floatColor) shows
// a NaN or an Inf the lighting made instead of the clamp hiding it.
ShaderSources withUnclampedTap(ShaderSources sources);

// The sources with specularWeight's guard of R.V < 0 gone: pow(R.V, n) as it
// stands, undefined in GLSL there (NaN on llvmpipe), so that a test can see its
// check of the float frame fire. (Its pow(0, 0) guard stays: the shader
// mutants take that one out.)
ShaderSources withoutPowGuard(ShaderSources sources);

}  // namespace glserve
