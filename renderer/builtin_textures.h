// The textures every context has (the paper's brick and wood, and white) and the three samplers, uploaded once per context.
#pragma once

#include <array>
#include <vector>

#include "gl_objects.h"
#include "model/frame_spec.h"
#include "model/mip_chain.h"

namespace glserve {

// Uploads mip levels (row 0 at t = 0) as a float RGBA texture: RGBA32F where
// linear filtering of it is supported, else RGBA16F.
gl::Texture2D uploadTexture(const std::vector<TextureLevel>& levels, bool float32Filterable);

class BuiltinTextures {
public:
    // `float32Filterable`: the context has OES_texture_float_linear.
    explicit BuiltinTextures(bool float32Filterable);

    GLuint texture(TextureName name) const { return textures_[static_cast<std::size_t>(name)].id(); }
    GLuint sampler(TextureFilter filter) const { return samplers_[static_cast<std::size_t>(filter)].id(); }

private:
    std::array<gl::Texture2D, 3> textures_;  // by TextureName
    std::array<gl::Sampler, 3> samplers_;    // by TextureFilter
};

}  // namespace glserve
