#include "builtin_textures.h"

#include "model/texture_gen.h"

namespace glserve {
namespace {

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

BuiltinTextures::BuiltinTextures(bool float32Filterable)
    : textures_{uploadTexture(builtinTextureLevels(TextureName::Brick), float32Filterable),
                uploadTexture(builtinTextureLevels(TextureName::Wood), float32Filterable),
                uploadTexture(builtinTextureLevels(TextureName::None), float32Filterable)},
      samplers_{makeSampler(TextureFilter::Nearest), makeSampler(TextureFilter::Bilinear),
                makeSampler(TextureFilter::Trilinear)} {}

}  // namespace glserve
