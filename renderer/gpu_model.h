// A loaded Model's GL resources, uploaded once per context: a VAO and buffers per primitive, its textures.
#pragma once

#include <vector>

#include "gl_objects.h"
#include "gpu_scene.h"
#include "model/frame_spec.h"
#include "model/model.h"
#include "shading_program.h"

namespace glserve {

class GpuModel {
public:
    // `float32Filterable`: the context has OES_texture_float_linear. Textures
    // go up as the house's do: float mip chains built on the CPU.
    GpuModel(const Model& model, bool float32Filterable);

    // Draws every primitive with `program` (already in use for `frame`): each
    // with its material's coefficients, or the frame's where
    // frame.overrideMaterial; with its own base texture where
    // frame.modelTextures, else the frame's built-in texture, both from `scene`
    // (which also gives the white texture where a primitive has none or no
    // texture coordinates, and the samplers).
    void draw(const ShadingProgram& program, const FrameSpec& frame, const GpuScene& scene) const;

    std::size_t primitiveCount() const { return primitives_.size(); }

private:
    struct GpuPrimitive {
        gl::VertexArray vertexArray;
        gl::Buffer vertices, indices;
        GLsizei indexCount = 0;
        std::uint32_t material = 0;
        bool hasTexCoords = false;
    };
    std::vector<GpuPrimitive> primitives_;
    std::vector<Material> materials_;      // the model's, as the shader takes them
    std::vector<int> baseTextures_;        // by material: index into textures_, -1 none
    std::vector<gl::Texture2D> textures_;
};

}  // namespace glserve
