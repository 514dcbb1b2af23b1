// The scene's GL resources, uploaded once per context: the mesh, the three textures, the samplers.
#pragma once

#include <array>

#include "model/frame_spec.h"
#include "gl_objects.h"
#include "model/mesh.h"
#include "model/mip_chain.h"

namespace glserve {

// Uploads mip levels (row 0 at t = 0) as a float RGBA texture: RGBA32F where
// linear filtering of it is supported, else RGBA16F.
gl::Texture2D uploadTexture(const std::vector<TextureLevel>& levels, bool float32Filterable);

class GpuScene {
public:
    // `float32Filterable`: the context has OES_texture_float_linear.
    GpuScene(const Mesh& mesh, bool float32Filterable);

    // Binds the VAO, the texture and sampler on unit 0, and draws every triangle.
    void draw(TextureName texture, TextureFilter filter) const;

    // The built-in textures and the samplers, for GpuModel's draws.
    GLuint texture(TextureName name) const { return textures_[static_cast<std::size_t>(name)].id(); }
    GLuint sampler(TextureFilter filter) const { return samplers_[static_cast<std::size_t>(filter)].id(); }
    std::size_t triangleCount() const { return static_cast<std::size_t>(indexCount_) / 3; }

private:
    gl::VertexArray vertexArray_;
    gl::Buffer vertices_, indices_;
    GLsizei indexCount_;
    std::array<gl::Texture2D, 3> textures_;  // by TextureName
    std::array<gl::Sampler, 3> samplers_;    // by TextureFilter
};

}  // namespace glserve
