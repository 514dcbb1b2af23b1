#include "gpu_scene.h"

#include <cstddef>
#include <numeric>
#include <vector>

#include "model/draw_order.h"
#include "shading_program.h"
#include "model/texture_gen.h"

namespace glserve {
namespace {

struct GpuVertex {  // the interleaved layout the VAO describes
    float position[3];
    float normal[3];
    float texCoord[2];
};

FeatureEdges featureEdges(const Mesh& mesh) {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> texCoords;
    for (const Vertex& v : mesh.vertices) {
        positions.emplace_back(v.position);
        normals.emplace_back(glm::normalize(v.normal));  // proportional normals shade alike: the shader normalizes
        texCoords.emplace_back(v.texCoord);
    }
    const std::vector<std::uint32_t> indices(mesh.indices.begin(), mesh.indices.end());
    return FeatureEdges(positions, normals, texCoords, {indices});
}

gl::Sampler makeSampler(TextureFilter filter) {
    gl::Sampler sampler;
    const GLint minFilter = filter == TextureFilter::Nearest    ? GL_NEAREST
                            : filter == TextureFilter::Bilinear ? GL_LINEAR
                                                                : GL_LINEAR_MIPMAP_LINEAR;
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MIN_FILTER, minFilter);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MAG_FILTER, filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
    return sampler;
}

}  // namespace

gl::Texture2D uploadTexture(const std::vector<TextureLevel>& levels, bool float32Filterable) {
    gl::Texture2D texture;
    glBindTexture(GL_TEXTURE_2D, texture.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (std::size_t i = 0; i < levels.size(); ++i)
        glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(i), float32Filterable ? GL_RGBA32F : GL_RGBA16F, levels[i].width,
                     levels[i].height, 0, GL_RGBA, GL_FLOAT, levels[i].rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(levels.size() - 1));
    gl::checkError("uploadTexture()");
    return texture;
}

GpuScene::GpuScene(const Mesh& mesh, bool float32Filterable)
    : meshIndices_(mesh.indices), indexCount_(static_cast<GLsizei>(mesh.indices.size())),
      textures_{uploadTexture(builtinTextureLevels(TextureName::Brick), float32Filterable),
                uploadTexture(builtinTextureLevels(TextureName::Wood), float32Filterable),
                uploadTexture(builtinTextureLevels(TextureName::None), float32Filterable)},
      samplers_{makeSampler(TextureFilter::Nearest), makeSampler(TextureFilter::Bilinear),
                makeSampler(TextureFilter::Trilinear)},
      edges_(featureEdges(mesh)) {
    std::vector<GpuVertex> data;
    data.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices)
        data.push_back({{float(v.position.x), float(v.position.y), float(v.position.z)},
                        {float(v.normal.x), float(v.normal.y), float(v.normal.z)},
                        {float(v.texCoord.x), float(v.texCoord.y)}});

    glBindVertexArray(vertexArray_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vertices_.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(GpuVertex)), data.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint16_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    auto attribute = [](GLuint location, GLint size, std::size_t offset) {
        glEnableVertexAttribArray(location);
        glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(GpuVertex), reinterpret_cast<const void*>(offset));
    };
    attribute(kPositionAttribute, 3, offsetof(GpuVertex, position));
    attribute(kNormalAttribute, 3, offsetof(GpuVertex, normal));
    attribute(kTexCoordAttribute, 2, offsetof(GpuVertex, texCoord));
    glBindVertexArray(0);
    gl::checkError("GpuScene: uploading the mesh");
    centroids_ = triangleCentroids(mesh);
    order_.resize(centroids_.size());
    std::iota(order_.begin(), order_.end(), 0u);
}

void GpuScene::orderFor(const glm::dmat4& modelView) {
    // Sorting is per frame on the CPU: worth it for the house's 14 triangles,
    // not for a --mesh of a hundred thousand (its own order is kept).
    constexpr std::size_t kMostTrianglesSorted = 4096;
    if (centroids_.size() > kMostTrianglesSorted) return;
    std::vector<std::uint32_t> order = nearestFirst(centroids_, modelView);
    if (order == order_) return;
    order_ = std::move(order);
    sorted_.clear();
    for (const std::uint32_t t : order_)
        for (int k = 0; k < 3; ++k) sorted_.push_back(meshIndices_[3 * t + static_cast<std::size_t>(k)]);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.id());
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(sorted_.size() * sizeof(std::uint16_t)), sorted_.data());
}

void GpuScene::draw(TextureName texture, TextureFilter filter, const glm::dmat4& modelView) {
    glBindVertexArray(vertexArray_.id());
    orderFor(modelView);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures_[static_cast<std::size_t>(texture)].id());
    glBindSampler(0, samplers_[static_cast<std::size_t>(filter)].id());
    glDrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_SHORT, nullptr);
    glBindVertexArray(0);
}

}  // namespace glserve
