// glserve's own PNG encoder for rendered frames: one pass, SIMD filters, one shaped Huffman code.
#pragma once

#include <string>

#include "model/image.h"

namespace glserve {

struct FastPngOptions {
    // false forces the scalar code on any CPU (the tests compare the two); the
    // bytes written never depend on it.
    bool simd = true;
};

// Writes `image` (RGB or RGBA, rows in either storage order) as a complete
// PNG into `out`, replacing its contents and reusing its capacity. With
// dropAlpha an RGBA image is written as RGB (the caller has checked that
// every alpha is 255). The image must be non-empty with a matching buffer.
void encodeFastPng(const Image& image, bool dropAlpha, std::string& out, const FastPngOptions& options = {});

}  // namespace glserve
