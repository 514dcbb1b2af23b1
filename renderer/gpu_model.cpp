#include "gpu_model.h"

#include <cstddef>

#include "model/mip_chain.h"

namespace glserve {
namespace {

struct GpuVertex {  // the interleaved layout of GpuScene's, so both programs' attributes fit
    float position[3];
    float normal[3];
    float texCoord[2];
};

}  // namespace

GpuModel::GpuModel(const Model& model, bool float32Filterable) {
    for (const PhongMaterial& m : model.materials) {
        materials_.push_back({m.ambient, m.diffuse, m.specular, m.shininess});
        baseTextures_.push_back(m.baseTexture);
    }
    for (const ModelTexture& t : model.textures) textures_.push_back(uploadTexture(buildMipChain(t.image), float32Filterable));
    for (const Primitive& p : model.primitives) {
        GpuPrimitive& gp = primitives_.emplace_back();
        gp.indexCount = static_cast<GLsizei>(p.indices.size());
        gp.material = p.material;
        gp.hasTexCoords = !p.texCoords.empty();
        std::vector<GpuVertex> data(p.positions.size());
        for (std::size_t i = 0; i < data.size(); ++i) {
            const glm::vec2 uv = gp.hasTexCoords ? p.texCoords[i] : glm::vec2(0.0f);
            data[i] = {{p.positions[i].x, p.positions[i].y, p.positions[i].z},
                       {p.normals[i].x, p.normals[i].y, p.normals[i].z},
                       {uv.x, uv.y}};
        }
        glBindVertexArray(gp.vertexArray.id());
        glBindBuffer(GL_ARRAY_BUFFER, gp.vertices.id());
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(GpuVertex)), data.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.indices.id());
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(p.indices.size() * sizeof(std::uint32_t)),
                     p.indices.data(), GL_STATIC_DRAW);
        auto attribute = [](GLuint location, GLint size, std::size_t offset) {
            glEnableVertexAttribArray(location);
            glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(GpuVertex), reinterpret_cast<const void*>(offset));
        };
        attribute(kPositionAttribute, 3, offsetof(GpuVertex, position));
        attribute(kNormalAttribute, 3, offsetof(GpuVertex, normal));
        attribute(kTexCoordAttribute, 2, offsetof(GpuVertex, texCoord));
        glBindVertexArray(0);
        gl::checkError(("GpuModel: uploading " + model.name).c_str());
    }
}

void GpuModel::draw(const ShadingProgram& program, const FrameSpec& frame, const GpuScene& scene) const {
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, scene.sampler(frame.filter));
    for (const GpuPrimitive& p : primitives_) {
        program.setMaterial(frame.overrideMaterial ? frame.material : materials_[p.material]);
        GLuint texture = scene.texture(TextureName::None);  // white: the material colours alone
        if (p.hasTexCoords) {
            const int own = baseTextures_[p.material];
            if (!frame.modelTextures) texture = scene.texture(frame.texture);
            else if (own >= 0) texture = textures_[static_cast<std::size_t>(own)].id();
        }
        glBindTexture(GL_TEXTURE_2D, texture);
        glBindVertexArray(p.vertexArray.id());
        glDrawElements(GL_TRIANGLES, p.indexCount, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
}

}  // namespace glserve
