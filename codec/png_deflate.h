// PNG encoding by our own row filters and libdeflate: the fast path of encodePng.
#pragma once

#include <string>

#include "png_codec.h"

namespace glserve {

// Same contract as encodePng (which calls this for PngEngine::Libdeflate);
// level 0 is not supported here (encodePng gives it to libpng).
std::string encodePngWithLibdeflate(const Image& image, const PngOptions& options, bool stripAlpha);

}  // namespace glserve
