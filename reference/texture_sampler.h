// CPU texture sampling by GL's rules (nearest, bilinear, trilinear; GL_REPEAT), for the reference renderer.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "model/frame_spec.h"
#include "model/mip_chain.h"

namespace glserve {

class TextureSampler {
public:
    // The same levels the GL path uploads (buildMipChain); they must outlive the sampler.
    explicit TextureSampler(const std::vector<TextureLevel>& levels);

    // Color in [0, 1] at (s, t); `lod` is GL's lambda (log2 of texels per pixel).
    glm::dvec3 sample(glm::dvec2 uv, double lod, TextureFilter filter) const;
    // The same with its alpha, which an alpha-masked material tests (PhongMaterial::coverageCutoff).
    glm::dvec4 sampleRgba(glm::dvec2 uv, double lod, TextureFilter filter) const;

    int width() const { return levels_.front().width; }
    int height() const { return levels_.front().height; }

private:
    glm::dvec4 texel(const TextureLevel& level, int i, int j) const;
    glm::dvec4 nearest(const TextureLevel& level, glm::dvec2 uv) const;
    glm::dvec4 bilinear(const TextureLevel& level, glm::dvec2 uv) const;

    const std::vector<TextureLevel>& levels_;
};

}  // namespace glserve
