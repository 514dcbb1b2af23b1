// The framebuffer a frame is drawn into: color + depth, optional MSAA resolved by a blit, readback.
#pragma once

#include "gl_objects.h"
#include "image.h"

namespace glserve {

class OffscreenTarget {
public:
    // samples 0 or 1: no MSAA. Throws GlError if the framebuffer is incomplete.
    OffscreenTarget(int width, int height, int samples);

    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }

    // Binds the framebuffer to draw into and sets the viewport.
    void bindForDrawing() const;
    // Resolves MSAA if any and reads RGBA8 into `out`, rows top to bottom.
    void readPixels(Image& out) const;

private:
    int width_, height_, samples_;
    gl::Framebuffer drawFramebuffer_;
    gl::Renderbuffer color_, depth_;
    // Only with MSAA: the single-sample target the blit resolves into.
    gl::Framebuffer resolveFramebuffer_;
    gl::Renderbuffer resolveColor_;
};

}  // namespace glserve
