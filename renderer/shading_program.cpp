#include "shading_program.h"

#include <glm/gtc/type_ptr.hpp>

#include "embedded_shaders.h"

namespace glserve {
namespace {

constexpr std::string_view kIncludeLine = "#pragma include \"lighting.glsl\"";

gl::Program build(const std::string& name, std::string_view vertexSource, std::string_view fragmentSource) {
    const auto vertex = gl::compileShader(GL_VERTEX_SHADER, std::string(vertexSource), name + ".vert");
    const auto fragment = gl::compileShader(GL_FRAGMENT_SHADER, std::string(fragmentSource), name + ".frag");
    return gl::linkProgram(vertex, fragment, name + " program",
                           {{kPositionAttribute, "a_position"},
                            {kNormalAttribute, "a_normal"},
                            {kTexCoordAttribute, "a_texCoord"},
                            {kNormalCoordAttribute, "a_normalCoord"},
                            {kColorAttribute, "a_color"}});
}

// Puts `defines` after the #version line (which must stay the first line).
std::string withDefines(std::string_view source, std::string_view defines) {
    std::string out(source);
    if (defines.empty()) return out;
    const auto eol = out.find('\n');
    out.insert(eol == std::string::npos ? out.size() : eol + 1, defines);
    return out;
}

// The program's source: its variant's defines after #version, the lighting code included.
std::string completed(std::string_view source, const ShaderSources& sources, NormalSource normals, AlphaTest alpha,
                      BaseTexture texture) {
    std::string defines;
    if (normals == NormalSource::Mapped) defines += "#define GLSERVE_NORMAL_MAP\n";
    if (alpha == AlphaTest::Mask) defines += "#define GLSERVE_ALPHA_MASK\n";
    if (texture == BaseTexture::White) defines += "#define GLSERVE_UNTEXTURED\n";
    return expandIncludes(withDefines(source, defines), sources.lighting);
}

std::string nameFor(Shading shading, NormalSource normals, AlphaTest alpha, BaseTexture texture) {
    return std::string(shadingString(shading)) + (normals == NormalSource::Mapped ? " normal-mapped" : "") +
           (alpha == AlphaTest::Mask ? " alpha-masked" : "") + (texture == BaseTexture::White ? " untextured" : "");
}

void setVec3(GLint location, const glm::dvec3& v) { glUniform3f(location, float(v.x), float(v.y), float(v.z)); }

}  // namespace

ShaderSources ShaderSources::builtin() {
    return {std::string(shaders::phong_vert), std::string(shaders::phong_frag), std::string(shaders::gouraud_vert),
            std::string(shaders::gouraud_frag), std::string(shaders::lighting_glsl)};
}

std::string expandIncludes(std::string_view source, std::string_view lighting) {
    std::string out(source);
    const auto at = out.find(kIncludeLine);
    if (at != std::string::npos) out.replace(at, kIncludeLine.size(), lighting);
    return out;
}

ShadingProgram::ShadingProgram(Shading shading, const ShaderSources& sources, NormalSource normals, AlphaTest alpha,
                               BaseTexture texture)
    : ShadingProgram(nameFor(shading, normals, alpha, texture),
                     completed(shading == Shading::Phong ? sources.phongVertex : sources.gouraudVertex, sources, normals, alpha,
                               texture),
                     completed(shading == Shading::Phong ? sources.phongFragment : sources.gouraudFragment, sources, normals,
                               alpha, texture),
                     normals, alpha, texture) {}

ShadingProgram::ShadingProgram(const std::string& name, std::string_view vertexSource, std::string_view fragmentSource,
                               NormalSource normals, AlphaTest alpha, BaseTexture texture)
    : program_(build(name, vertexSource, fragmentSource)), normals_(normals) {
    gl::UniformLookup location(program_);
    if (normals == NormalSource::Mapped) normalMap_ = location("u_normalMap");
    if (alpha == AlphaTest::Mask) {
        alphaCutoff_ = location("u_alphaCutoff");
        baseAlpha_ = location("u_baseAlpha");
    }
    modelView_ = location("u_modelView");
    projection_ = location("u_projection");
    normalMatrix_ = location("u_normalMatrix");
    if (texture == BaseTexture::Sampled) texture_ = location("u_texture");
    lightPosition_ = location("u_lightPosition");
    lightAmbient_ = location("u_lightAmbient");
    lightDiffuse_ = location("u_lightDiffuse");
    lightSpecular_ = location("u_lightSpecular");
    materialAmbient_ = location("u_materialAmbient");
    materialDiffuse_ = location("u_materialDiffuse");
    materialSpecular_ = location("u_materialSpecular");
    shininess_ = location("u_shininess");
    vertexColors_ = location("u_vertexColors");
    location.requireAll("ShadingProgram: the " + name + " program",
                        "which the renderer sets; declare and use it in the shader (GLSL drops unused uniforms)");
}

void ShadingProgram::use(const FrameSpec& frame) const {
    glUseProgram(program_.id());
    const glm::mat4 modelView(frame.camera.modelView);
    const glm::mat4 projection(frame.camera.projection);
    const glm::mat3 normalMatrix(frame.camera.normalMatrix);
    glUniformMatrix4fv(modelView_, 1, GL_FALSE, glm::value_ptr(modelView));
    glUniformMatrix4fv(projection_, 1, GL_FALSE, glm::value_ptr(projection));
    glUniformMatrix3fv(normalMatrix_, 1, GL_FALSE, glm::value_ptr(normalMatrix));
    if (texture_ >= 0) glUniform1i(texture_, 0);
    if (normals_ == NormalSource::Mapped) glUniform1i(normalMap_, kNormalMapUnit);
    setVec3(lightPosition_, frame.light.position);
    setVec3(lightAmbient_, frame.light.ambient);
    setVec3(lightDiffuse_, frame.light.diffuse);
    setVec3(lightSpecular_, frame.light.specular);
    setMaterial(frame.material.value_or(Material{}));
    setVertexColors(false);
}

void ShadingProgram::setVertexColors(bool on) const { glUniform1i(vertexColors_, on ? 1 : 0); }

void ShadingProgram::setMaterial(const Material& material) const {
    setVec3(materialAmbient_, material.ambient);
    setVec3(materialDiffuse_, material.diffuse);
    setVec3(materialSpecular_, material.specular);
    glUniform1f(shininess_, static_cast<float>(material.shininess));
}

void ShadingProgram::setAlphaCutoff(double cutoff, double baseAlpha) const {
    if (alphaCutoff_ < 0) return;  // not a masked program: nothing is tested
    glUniform1f(alphaCutoff_, static_cast<float>(cutoff));
    glUniform1f(baseAlpha_, static_cast<float>(baseAlpha));
}

}  // namespace glserve
