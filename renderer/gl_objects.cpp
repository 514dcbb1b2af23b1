#include "gl_objects.h"

#include <vector>

namespace glserve::gl {
namespace {

std::string glErrorName(GLenum error) {
    switch (error) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        default: return "GL error " + std::to_string(error);
    }
}

template <typename GetIv, typename GetLog>
std::string infoLog(GLuint id, GetIv getIv, GetLog getLog) {
    GLint length = 0;
    getIv(id, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1));
    getLog(id, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return std::string(log.data());
}

}  // namespace

void checkError(const char* what) {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) throw GlError(std::string(what) + ": " + glErrorName(error));
}

Shader compileShader(GLenum stage, const std::string& source, const std::string& name) {
    Shader shader(glCreateShader(stage));
    if (shader.id() == 0) throw GlError("cannot create a shader for " + name);
    const char* text = source.c_str();
    glShaderSource(shader.id(), 1, &text, nullptr);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) throw GlError("cannot compile " + name + ": " + infoLog(shader.id(), glGetShaderiv, glGetShaderInfoLog));
    return shader;
}

Program linkProgram(const Shader& vertex, const Shader& fragment, const std::string& name,
                    std::initializer_list<AttributeBinding> attributes) {
    Program program;
    for (const auto& a : attributes) glBindAttribLocation(program.id(), a.location, a.name);
    glAttachShader(program.id(), vertex.id());
    glAttachShader(program.id(), fragment.id());
    glLinkProgram(program.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) throw GlError("cannot link " + name + ": " + infoLog(program.id(), glGetProgramiv, glGetProgramInfoLog));
    return program;
}

GLint UniformLookup::operator()(const char* uniform) {
    const GLint at = glGetUniformLocation(program_, uniform);
    if (at == -1) missing_ += (missing_.empty() ? "" : ", ") + std::string(uniform);
    return at;
}

void UniformLookup::requireAll(const std::string& what, const std::string& why) const {
    if (!missing_.empty()) throw GlError(what + " has no active uniform " + missing_ + ", " + why);
}

}  // namespace glserve::gl
