// The full-screen passes after drawing (shaders/fullscreen.vert and one fragment
// shader each): the MSAA shader resolve and FXAA.
#pragma once

#include <string>
#include <string_view>

#include "gl_objects.h"

namespace glserve {

class PostProgram {
public:
    enum class Pass {
        MsaaResolve,  // msaa_resolve.frag: mean of a multisampled texture's samples (GLSL ES 3.10)
        Fxaa,         // fxaa.frag: the edge filter
    };

    // Compiles and links; throws GlError (with the driver's log) if it cannot,
    // or if the program lacks a uniform that draw() sets.
    explicit PostProgram(Pass pass);

    // Draws the full-screen triangle into the bound framebuffer, reading the
    // texture bound on unit 0 (OffscreenTarget::bindForPostPass()).
    // `param`: the sample count (MsaaResolve); unused by Fxaa.
    // `width`, `height`: the source texture's size (FXAA's texel size).
    void draw(int param, int width, int height) const;

private:
    Pass pass_;
    gl::Program program_;
    gl::VertexArray empty_;  // the triangle has no attributes, but a draw wants a VAO bound
    GLint source_ = -1, param_ = -1;
};

}  // namespace glserve
