// A rendered frame as the bytes and media type its request asked for (PNG or JPEG).
#pragma once

#include <string>
#include <string_view>

#include "model/image.h"
#include "render_request.h"

namespace glserve {

struct EncodedFrame {
    std::string bytes;
    std::string_view contentType;  // "image/png" or "image/jpeg"
};

EncodedFrame encodeFrame(const Image& image, const RenderRequest& request);

}  // namespace glserve
