#include "frame_encoding.h"

namespace glserve {

EncodedFrame encodeFrame(const Image& image, const RenderRequest& request) {
    if (request.format == FrameFormat::Jpeg) return {encodeJpeg(image, request.jpeg), "image/jpeg"};
    return {encodePng(image, request.png), "image/png"};
}

}  // namespace glserve
