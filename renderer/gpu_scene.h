// The scene's GL resources, uploaded once per context: the mesh, the three textures, the samplers.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "model/feature_edges.h"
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

    // Binds the VAO, the texture and sampler on unit 0, and draws every
    // triangle, nearest first for this modelView (see drawOrder).
    void draw(TextureName texture, TextureFilter filter, const glm::dmat4& modelView);

    // The built-in textures and the samplers, for GpuModel's draws.
    GLuint texture(TextureName name) const { return textures_[static_cast<std::size_t>(name)].id(); }
    GLuint sampler(TextureFilter filter) const { return samplers_[static_cast<std::size_t>(filter)].id(); }
    std::size_t triangleCount() const { return static_cast<std::size_t>(indexCount_) / 3; }
    // The mesh's feature edges that can show from `eye` (model space), for the edge pass (FeatureEdges::appendVisible).
    // The house is drawn without culling (its inside shows).
    void appendEdges(const glm::dvec3& eye, EdgeLines& out) const { edges_.appendVisible(0, eye, false, out); }

private:
    // Uploads the triangles nearest first for this view (model/draw_order.h)
    // unless they already are: llvmpipe tests depth before shading, so a
    // hidden face drawn after the face in front of it costs no shading.
    // Measured: 1.4-1.8x the house's render-and-readback frames/s at 512.
    void orderFor(const glm::dmat4& modelView);

    gl::VertexArray vertexArray_;
    std::vector<std::uint16_t> meshIndices_;     // the mesh's, in its order
    std::vector<glm::dvec3> centroids_;          // one per triangle
    std::vector<std::uint32_t> order_;           // triangle indices as last uploaded
    std::vector<std::uint16_t> sorted_;          // scratch: indices in that order
    gl::Buffer vertices_, indices_;
    GLsizei indexCount_;
    std::array<gl::Texture2D, 3> textures_;  // by TextureName
    std::array<gl::Sampler, 3> samplers_;    // by TextureFilter
    FeatureEdges edges_;
};

}  // namespace glserve
