// Move-only owners of GL object names (buffers, textures, programs, framebuffers...).
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

#include <GLES3/gl3.h>

namespace glserve::gl {

struct GlError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Throws GlError naming `what` if GL recorded an error since the last check.
void checkError(const char* what);

// Owns one GL name; `Traits` says how to make and delete it.
template <typename Traits>
class Object {
public:
    Object() : id_(Traits::create()) {
        if (id_ == 0) throw GlError(std::string("cannot create a GL ") + Traits::kind);
    }
    explicit Object(GLuint adopted) : id_(adopted) {}
    ~Object() {
        if (id_ != 0) Traits::destroy(id_);
    }
    Object(Object&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    Object& operator=(Object&& other) noexcept {
        if (this != &other) {
            if (id_ != 0) Traits::destroy(id_);
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;

    GLuint id() const { return id_; }

private:
    GLuint id_;
};

#define GLSERVE_GL_GEN_TRAITS(Name, gen, del)                 \
    struct Name##Traits {                                     \
        static constexpr const char* kind = #Name;            \
        static GLuint create() {                              \
            GLuint id = 0;                                    \
            gen(1, &id);                                      \
            return id;                                        \
        }                                                     \
        static void destroy(GLuint id) { del(1, &id); }       \
    };                                                        \
    using Name = Object<Name##Traits>;

GLSERVE_GL_GEN_TRAITS(Buffer, glGenBuffers, glDeleteBuffers)
GLSERVE_GL_GEN_TRAITS(VertexArray, glGenVertexArrays, glDeleteVertexArrays)
GLSERVE_GL_GEN_TRAITS(Texture2D, glGenTextures, glDeleteTextures)
GLSERVE_GL_GEN_TRAITS(Sampler, glGenSamplers, glDeleteSamplers)
GLSERVE_GL_GEN_TRAITS(Renderbuffer, glGenRenderbuffers, glDeleteRenderbuffers)
GLSERVE_GL_GEN_TRAITS(Framebuffer, glGenFramebuffers, glDeleteFramebuffers)
#undef GLSERVE_GL_GEN_TRAITS

struct ProgramTraits {
    static constexpr const char* kind = "program";
    static GLuint create() { return glCreateProgram(); }
    static void destroy(GLuint id) { glDeleteProgram(id); }
};
using Program = Object<ProgramTraits>;

struct ShaderTraits {
    static constexpr const char* kind = "shader";
    static GLuint create() { return 0; }  // shaders are made with a stage: see compileShader
    static void destroy(GLuint id) { glDeleteShader(id); }
};
using Shader = Object<ShaderTraits>;

// Compiles one stage; throws GlError with the driver's log and `name`.
Shader compileShader(GLenum stage, const std::string& source, const std::string& name);
struct AttributeBinding {
    GLuint location;
    const char* name;
};

// Binds the attributes, links the stages; throws GlError with the driver's log and `name`.
Program linkProgram(const Shader& vertex, const Shader& fragment, const std::string& name,
                    std::initializer_list<AttributeBinding> attributes);

// Looks up a linked program's uniforms and collects the ones it lacks:
// glGetUniformLocation gives -1 for a uniform the program lacks (GLSL drops
// unused ones), and glUniform* on -1 is a silent no-op, so a program that
// lacks one the renderer sets is refused, every missing name in one message.
class UniformLookup {
public:
    explicit UniformLookup(const Program& program) : program_(program.id()) {}
    GLint operator()(const char* uniform);
    // Throws GlError "<what> has no active uniform <names>, <why>" if any was missing.
    void requireAll(const std::string& what, const std::string& why) const;

private:
    GLuint program_;
    std::string missing_;
};

}  // namespace glserve::gl
