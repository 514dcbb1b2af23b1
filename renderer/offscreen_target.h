// The framebuffer a frame is drawn into: color + depth, optional MSAA resolved by a blit, readback.
#pragma once

#include "gl_objects.h"
#include <vector>

#include "model/image.h"

namespace glserve {

class OffscreenTarget {
public:
    // samples 0 or 1: no MSAA; floatColor: RGBA32F instead of RGBA8 (no MSAA then).
    // Throws GlError if the framebuffer is incomplete.
    OffscreenTarget(int width, int height, int samples, bool floatColor = false);

    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    bool floatColor() const { return floatColor_; }
    // Storage this target holds: color and depth per sample, plus the resolve target.
    std::size_t bytes() const;

    // Binds the framebuffer to draw into and sets the viewport.
    void bindForDrawing() const;
    // With MSAA, blits the samples into the single-sample target that
    // readPixels reads; without, nothing. Returns before the GPU finishes.
    void resolve() const;
    // Reads RGBA8 into `out` (bottom row first, as GL stores it; reusing its
    // buffer when the size matches). Call resolve() first.
    void readPixels(Image& out) const;
    // Reads the RGBA32F target (4 floats a pixel, rows top to bottom): the
    // clamped color as 8-bit frames get it, and the shader's color before the clamp.
    void readPixels(std::vector<float>& clamped, std::vector<float>& unclamped) const;

private:
    void bindForReading() const;

    int width_, height_, samples_;
    bool floatColor_;
    gl::Framebuffer drawFramebuffer_;
    gl::Renderbuffer color_, depth_;
    gl::Renderbuffer unclampedColor_;  // float targets only: the shader's o_unclamped
    // Only with MSAA: the single-sample target the blit resolves into.
    gl::Framebuffer resolveFramebuffer_;
    gl::Renderbuffer resolveColor_;
};

}  // namespace glserve
