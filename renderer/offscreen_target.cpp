#include "offscreen_target.h"

#include <GLES3/gl31.h>  // multisampled textures (MsaaShader)

#include <algorithm>
#include <cstring>
#include <utility>
#include <string>
#include <vector>

namespace glserve {
namespace {

void allocate(const gl::Renderbuffer& buffer, int samples, GLenum format, int width, int height) {
    glBindRenderbuffer(GL_RENDERBUFFER, buffer.id());
    if (samples > 1)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    else
        glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
}

void requireComplete(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw gl::GlError(std::string("OffscreenTarget: ") + what + " framebuffer incomplete (status " +
                          std::to_string(status) + ")");
}

// GL's row 0 is the bottom; float frames (tests only) list rows from the top.
void flipRows(float* data, std::size_t rowLength, int height) {
    std::vector<float> scratch(rowLength);
    for (int top = 0, bottom = height - 1; top < bottom; ++top, --bottom) {
        float* a = data + rowLength * top;
        float* b = data + rowLength * bottom;
        std::memcpy(scratch.data(), a, rowLength * sizeof(float));
        std::memcpy(a, b, rowLength * sizeof(float));
        std::memcpy(b, scratch.data(), rowLength * sizeof(float));
    }
}

GLint renderbufferSamples(const gl::Renderbuffer& buffer) {
    GLint samples = 0;
    glBindRenderbuffer(GL_RENDERBUFFER, buffer.id());
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &samples);
    return samples;
}

}  // namespace

OffscreenTarget::OffscreenTarget(int width, int height, int samples, bool floatColor, Antialiasing method)
    : width_(width), height_(height),
      samples_(samples > 1 && !floatColor && (method == Antialiasing::Msaa || method == Antialiasing::MsaaShader) ? samples : 0),
      floatColor_(floatColor), method_(floatColor ? Antialiasing::Msaa : method),
      drawWidth_(method_ == Antialiasing::Ssaa2 ? 2 * width : width),
      drawHeight_(method_ == Antialiasing::Ssaa2 ? 2 * height : height) {
    if (method_ == Antialiasing::MsaaShader && samples_ < 2)
        throw gl::GlError("OffscreenTarget: a shader resolve needs 2 or more samples, not " + std::to_string(samples));
    if (method_ != Antialiasing::Gpaa) allocate(depth_, samples_, GL_DEPTH_COMPONENT24, drawWidth_, drawHeight_);
    glBindFramebuffer(GL_FRAMEBUFFER, drawFramebuffer_.id());
    if (method_ == Antialiasing::Msaa) {
        allocate(color_, samples_, floatColor ? GL_RGBA32F : GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
        actualSamples_ = samples_ > 1 ? renderbufferSamples(color_) : 0;
        glBindFramebuffer(GL_FRAMEBUFFER, drawFramebuffer_.id());
    } else if (method_ == Antialiasing::MsaaShader) {
        glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, colorTexture_.id());
        // Fixed sample locations: the same pattern as the depth renderbuffer's.
        glTexStorage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, samples_, GL_RGBA8, width, height, GL_TRUE);
        glGetTexLevelParameteriv(GL_TEXTURE_2D_MULTISAMPLE, 0, GL_TEXTURE_SAMPLES, &actualSamples_);
        glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D_MULTISAMPLE, colorTexture_.id(), 0);
        // The depth renderbuffer must have as many samples as the color.
        if (renderbufferSamples(depth_) != actualSamples_)
            throw gl::GlError("OffscreenTarget: the multisampled color texture has " + std::to_string(actualSamples_) +
                              " samples, its depth buffer " + std::to_string(renderbufferSamples(depth_)));
        glBindFramebuffer(GL_FRAMEBUFFER, drawFramebuffer_.id());
    } else {
        glBindTexture(GL_TEXTURE_2D, colorTexture_.id());
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, drawWidth_, drawHeight_);
        // FXAA's taps fall between texel centers on purpose: bilinear. The
        // downsampling pass uses texelFetch, which filters nothing.
        const GLint filter = method_ == Antialiasing::Fxaa ? GL_LINEAR : GL_NEAREST;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glBindTexture(GL_TEXTURE_2D, 0);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colorTexture_.id(), 0);
    }
    if (method_ == Antialiasing::Gpaa) {
        // The edge pass reads depth (texelFetch), so it is a texture here.
        glBindTexture(GL_TEXTURE_2D, depthTexture_.id());
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT24, width, height);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTexture(GL_TEXTURE_2D, 0);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depthTexture_.id(), 0);
    } else {
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
    }
    if (floatColor_) {
        allocate(unclampedColor_, 0, GL_RGBA32F, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, unclampedColor_.id());
        const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glDrawBuffers(2, buffers);
    }
    requireComplete("draw");
    if (hasResolveTarget()) {
        allocate(resolveColor_, 0, GL_RGBA8, width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, resolveFramebuffer_.id());
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveColor_.id());
        requireComplete("resolve");
    }
    gl::checkError("OffscreenTarget: allocating");
}

std::size_t OffscreenTarget::bytes() const {
    const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
    const std::size_t drawn = static_cast<std::size_t>(drawWidth_) * drawHeight_;
    const std::size_t perSample = (floatColor_ ? 16 : 4) + 4;  // color + 24-bit depth, padded
    return drawn * perSample * std::max({actualSamples_, samples_, 1}) + (hasResolveTarget() ? pixels * 4 : 0);
}

void OffscreenTarget::bindForDrawing() const {
    glBindFramebuffer(GL_FRAMEBUFFER, drawFramebuffer_.id());
    glViewport(0, 0, drawWidth_, drawHeight_);
}

void OffscreenTarget::bindForPostPass() const {
    if (method_ == Antialiasing::Msaa) throw gl::GlError("OffscreenTarget::bindForPostPass(): MSAA resolves by a blit");
    glBindFramebuffer(GL_FRAMEBUFFER, resolveFramebuffer_.id());
    glViewport(0, 0, width_, height_);
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, 0);  // the scene's sampler objects would override this texture's own filter
    glBindTexture(method_ == Antialiasing::MsaaShader ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D, colorTexture_.id());
}

void OffscreenTarget::bindForEdgePass() const {
    if (method_ != Antialiasing::Gpaa) throw gl::GlError("OffscreenTarget::bindForEdgePass(): the target is not for gpaa");
    glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFramebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFramebuffer_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, resolveFramebuffer_.id());
    glViewport(0, 0, width_, height_);
    glActiveTexture(GL_TEXTURE1);
    glBindSampler(1, 0);
    glBindTexture(GL_TEXTURE_2D, depthTexture_.id());
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, 0);
    glBindTexture(GL_TEXTURE_2D, colorTexture_.id());
}

void OffscreenTarget::resolve() const {
    if (method_ != Antialiasing::Msaa || samples_ <= 1) return;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFramebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFramebuffer_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

void OffscreenTarget::downsample() const {
    if (method_ != Antialiasing::Ssaa2) throw gl::GlError("OffscreenTarget::downsample(): the target is not for ssaa2");
    glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFramebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFramebuffer_.id());
    glBlitFramebuffer(0, 0, drawWidth_, drawHeight_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_LINEAR);
}

void OffscreenTarget::bindForReading() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, hasResolveTarget() ? resolveFramebuffer_.id() : drawFramebuffer_.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
}

void OffscreenTarget::readPixels(Image& out) const {
    if (floatColor_) throw gl::GlError("OffscreenTarget::readPixels(): the target is float; read floats");
    bindForReading();
    // Reuse the caller's buffer when it has the size already: no frame-sized allocation per request.
    if (out.width != width_ || out.height != height_ || out.channels != 4) out = Image(width_, height_, 4);
    out.bottomUp = true;  // as GL writes it; Image::row() hides the order
    // RGBA: the format llvmpipe reads fastest (RGB is ~5x slower).
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
    gl::checkError("OffscreenTarget::readPixels()");
}

void OffscreenTarget::readPixels(std::vector<float>& clamped, std::vector<float>& unclamped) const {
    if (!floatColor_) throw gl::GlError("OffscreenTarget::readPixels(): the target is 8-bit; read an Image");
    bindForReading();
    for (auto [attachment, out] : {std::pair{GL_COLOR_ATTACHMENT0, &clamped}, std::pair{GL_COLOR_ATTACHMENT1, &unclamped}}) {
        glReadBuffer(attachment);
        out->resize(static_cast<std::size_t>(width_) * height_ * 4);
        glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, out->data());
        flipRows(out->data(), static_cast<std::size_t>(width_) * 4, height_);
    }
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl::checkError("OffscreenTarget::readPixels(float)");
}

}  // namespace glserve
