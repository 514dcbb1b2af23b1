// The Phong and Gouraud GL programs (shaders/*.vert, *.frag, built in) and their uniforms.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "model/frame_spec.h"
#include "gl_objects.h"

namespace glserve {

// Attribute locations, bound before linking so the mesh's VAO serves both programs.
enum AttributeLocation : GLuint {
    kPositionAttribute = 0,
    kNormalAttribute = 1,
    kTexCoordAttribute = 2,
    kNormalCoordAttribute = 3,  // a level's normal-map coordinates (the normal-mapped Phong program only)
    kColorAttribute = 4,        // a vertex colour, read only where u_vertexColors says the primitive has them
};

// The texture unit a normal-mapped program reads its map from (unit 0 is the base texture).
constexpr GLint kNormalMapUnit = 1;

// Where the Phong program's per-fragment normal comes from.
enum class NormalSource {
    Interpolated,  // the vertex normals, interpolated
    Mapped,        // the level's normal map (model/normal_map.h), GLSERVE_NORMAL_MAP in the shaders
};

// The sources of the lighting programs (shaders/, built in), which tests
// may replace by variants of their own (a guard removed, an extra output).
struct ShaderSources {
    std::string phongVertex, phongFragment, gouraudVertex, gouraudFragment;
    std::string lighting;  // lighting.glsl, what `#pragma include "lighting.glsl"` stands for
    static ShaderSources builtin();
};

// Replaces `#pragma include "lighting.glsl"` with `lighting`.
std::string expandIncludes(std::string_view source, std::string_view lighting);

// Whether the program discards fragments whose coverage alpha is under the
// material's cutoff (GLSERVE_ALPHA_MASK): a program of its own, since a
// discard anywhere in a shader costs llvmpipe its early depth test.
enum class AlphaTest { Off, Mask };

// Whether the program samples the base texture (unit 0) or takes white
// without a sample (GLSERVE_UNTEXTURED), for a primitive whose texture is the
// white one: the same bytes either way (white is exactly 1), and on llvmpipe
// the sample of a 1x1 texture is 7% of the engine's frame without MSAA.
enum class BaseTexture { Sampled, White };

class ShadingProgram {
public:
    explicit ShadingProgram(Shading shading, const ShaderSources& sources = ShaderSources::builtin(),
                            NormalSource normals = NormalSource::Interpolated, AlphaTest alpha = AlphaTest::Off,
                            BaseTexture texture = BaseTexture::Sampled);
    // From complete sources; `name` goes into every error.
    // Throws GlError if the linked program lacks a uniform that use() sets: a
    // renamed or optimized-out uniform would otherwise be silently left unset.
    ShadingProgram(const std::string& name, std::string_view vertexSource, std::string_view fragmentSource,
                   NormalSource normals = NormalSource::Interpolated, AlphaTest alpha = AlphaTest::Off,
                   BaseTexture texture = BaseTexture::Sampled);

    NormalSource normals() const { return normals_; }
    // Sets the cutoff and the material's base alpha (an AlphaTest::Mask program in use).
    void setAlphaCutoff(double cutoff, double baseAlpha) const;

    // Binds the program and sets every uniform of the frame.
    void use(const FrameSpec& frame) const;
    // Sets the material's uniforms of the program in use (a model's draws, one material each).
    void setMaterial(const Material& material) const;
    // Whether the primitives that follow tint by their vertex colours (a_color); use() turns it off.
    void setVertexColors(bool on) const;

private:
    gl::Program program_;
    NormalSource normals_;
    GLint modelView_, projection_, normalMatrix_, texture_ = -1, normalMap_ = -1, alphaCutoff_ = -1, baseAlpha_ = -1;
    GLint lightPosition_, lightAmbient_, lightDiffuse_, lightSpecular_;
    GLint materialAmbient_, materialDiffuse_, materialSpecular_, shininess_, vertexColors_;
};

}  // namespace glserve
