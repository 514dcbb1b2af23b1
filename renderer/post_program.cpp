#include "post_program.h"

#include "embedded_shaders.h"

namespace glserve {
namespace {

struct PassSource {
    const char* name;
    std::string_view fragment;
    const char* sourceUniform;
    const char* paramUniform;  // nullptr: none
};

PassSource sourceOf(PostProgram::Pass pass) {
    switch (pass) {
        case PostProgram::Pass::MsaaResolve: return {"msaa_resolve", shaders::msaa_resolve_frag, "u_samples", "u_sampleCount"};
        case PostProgram::Pass::Fxaa: return {"fxaa", shaders::fxaa_frag, "u_frame", "u_texelSize"};
    }
    return {"fxaa", shaders::fxaa_frag, "u_frame", "u_texelSize"};
}

// GLSL ES links only stages of one version: the vertex stage takes the fragment stage's.
std::string vertexFor(std::string_view fragment) {
    std::string vertex(shaders::fullscreen_vert);
    const auto vertexEol = vertex.find('\n');
    const auto fragmentEol = fragment.find('\n');
    vertex.replace(0, vertexEol, fragment.substr(0, fragmentEol));
    return vertex;
}

gl::Program build(const PassSource& source) {
    const auto vertex = gl::compileShader(GL_VERTEX_SHADER, vertexFor(source.fragment), std::string("fullscreen.vert for ") + source.name);
    const auto fragment = gl::compileShader(GL_FRAGMENT_SHADER, std::string(source.fragment), std::string(source.name) + ".frag");
    return gl::linkProgram(vertex, fragment, std::string(source.name) + " program", {});
}

}  // namespace

PostProgram::PostProgram(Pass pass) : pass_(pass), program_(build(sourceOf(pass))) {
    const PassSource source = sourceOf(pass);
    gl::UniformLookup location(program_);
    source_ = location(source.sourceUniform);
    param_ = location(source.paramUniform);
    location.requireAll(std::string("PostProgram: the ") + source.name + " program", "which the renderer sets");
}

void PostProgram::draw(int param, int width, int height) const {
    glUseProgram(program_.id());
    glUniform1i(source_, 0);
    if (pass_ == Pass::Fxaa)
        glUniform2f(param_, 1.0f / static_cast<float>(width), 1.0f / static_cast<float>(height));
    else
        glUniform1i(param_, param);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(empty_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
}

}  // namespace glserve
