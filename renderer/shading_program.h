// The Phong and Gouraud GL programs (shaders/*.vert, *.frag, built in) and their uniforms.
#pragma once

#include <string>
#include <string_view>

#include "model/frame_spec.h"
#include "gl_objects.h"

namespace glserve {

// Attribute locations, bound before linking so the mesh's VAO serves both programs.
enum AttributeLocation : GLuint { kPositionAttribute = 0, kNormalAttribute = 1, kTexCoordAttribute = 2 };

// Replaces `#pragma include "lighting.glsl"` with the shared lighting code.
std::string expandIncludes(std::string_view source);

class ShadingProgram {
public:
    explicit ShadingProgram(Shading shading);

    // Binds the program and sets every uniform of the frame.
    void use(const FrameSpec& frame) const;

private:
    gl::Program program_;
    GLint modelView_, projection_, normalMatrix_, texture_;
    GLint lightPosition_, lightAmbient_, lightDiffuse_, lightSpecular_;
    GLint materialAmbient_, materialDiffuse_, materialSpecular_, shininess_;
};

}  // namespace glserve
