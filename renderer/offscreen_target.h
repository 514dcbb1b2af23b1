// The framebuffer a frame is drawn into: color + depth; MSAA resolved by a blit, or
// color kept in a texture for a pass that resolves or filters it; readback.
#pragma once

#include "gl_objects.h"
#include <vector>

#include "model/frame_spec.h"
#include "model/image.h"

namespace glserve {

class OffscreenTarget {
public:
    // samples 0 or 1: no MSAA; floatColor: RGBA32F instead of RGBA8 (no MSAA
    // then, and `method` must be Msaa). `method` says where color goes:
    // - Msaa: renderbuffers; with samples > 1 resolved by resolve()'s blit.
    // - MsaaShader: a multisampled texture (samples 2 or 4; GLES 3.1) for a resolve pass.
    // - Fxaa: a single-sample texture, bilinear, for the edge filter's pass.
    // - Ssaa2: single-sample color of twice the width and height, halved by downsample().
    // - Gpaa: single-sample color and depth textures; the color is copied to
    //   the read-back target, over which the edge pass draws, reading both.
    // Throws GlError if a framebuffer is incomplete.
    OffscreenTarget(int width, int height, int samples, bool floatColor = false,
                    Antialiasing method = Antialiasing::Msaa);

    int width() const { return width_; }    // the frame's, as read back
    int height() const { return height_; }
    int samples() const { return samples_; }  // as asked
    // The samples GL gave (at least those asked; llvmpipe may round 2 up to 4).
    int actualSamples() const { return actualSamples_; }
    bool floatColor() const { return floatColor_; }
    Antialiasing method() const { return method_; }
    // Storage this target holds: color and depth per sample, plus the resolve target.
    std::size_t bytes() const;

    // Binds the framebuffer to draw into and sets the viewport (twice the frame's size for Ssaa2).
    void bindForDrawing() const;
    // With MSAA (Msaa), blits the samples into the single-sample target that
    // readPixels reads; otherwise nothing. Returns before the GPU finishes.
    void resolve() const;
    // For Ssaa2: halves the drawn color into the single-sample target that
    // readPixels reads by a linear blit, each pixel the mean of its 2x2 (a
    // 2:1 linear blit samples where four texels meet): within 1/255 of the
    // shader's float mean, in 2.0 against 5.1 ms at 512 on llvmpipe.
    void downsample() const;
    // For the other methods: binds the single-sample target that readPixels
    // reads as the one to draw into, with the frame's viewport, and the drawn
    // color texture on unit 0 (GL_TEXTURE_2D_MULTISAMPLE for MsaaShader), for
    // a full-screen pass. Throws GlError for Msaa.
    void bindForPostPass() const;
    // For Gpaa: copies the drawn color into the single-sample target that
    // readPixels reads, binds that to draw into, with the frame's viewport,
    // the drawn color texture on unit 0 and the depth texture on unit 1, for
    // the edge pass, which overwrites only the pixels its lines cover. Throws
    // GlError for other methods.
    void bindForEdgePass() const;
    // Reads RGBA8 into `out` (bottom row first, as GL stores it; reusing its
    // buffer when the size matches). Call resolve() first.
    void readPixels(Image& out) const;
    // Reads the RGBA32F target (4 floats a pixel, rows top to bottom): the
    // clamped color as 8-bit frames get it, and the shader's color before the clamp.
    void readPixels(std::vector<float>& clamped, std::vector<float>& unclamped) const;

private:
    void bindForReading() const;

    bool hasResolveTarget() const { return samples_ > 1 || method_ != Antialiasing::Msaa; }

    int width_, height_, samples_, actualSamples_ = 0;
    bool floatColor_;
    Antialiasing method_;
    int drawWidth_, drawHeight_;  // the drawn size: the frame's, or twice it (Ssaa2)
    gl::Framebuffer drawFramebuffer_;
    gl::Renderbuffer color_, depth_;  // color_ unused where colorTexture_ holds the color
    gl::Texture2D colorTexture_;      // all but Msaa: what the post pass reads
    gl::Texture2D depthTexture_;      // Gpaa: the depth the edge pass reads (depth_ unused then)
    gl::Renderbuffer unclampedColor_;  // float targets only: the shader's o_unclamped
    // With MSAA or a post pass: the single-sample target that readPixels reads.
    gl::Framebuffer resolveFramebuffer_;
    gl::Renderbuffer resolveColor_;
};

}  // namespace glserve
