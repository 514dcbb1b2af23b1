// Model textures from their file bytes: PNG or JPEG by their signature, the decoder model/ is handed.
#pragma once

#include <cstdint>
#include <span>

#include "model/image.h"
#include "model/model.h"

namespace glserve {

// Decodes a PNG or a JPEG (told apart by their first bytes, never by a file
// name or a mime type, which a hostile file may get wrong) into RGBA8, row 0
// at the top; throws PngError, JpegError, or std::runtime_error for anything
// else. Refuses a size past `limits` from the header, before allocating its pixels.
Image decodeTextureImage(std::span<const std::uint8_t> bytes, const ImageLimits& limits);

// decodeTextureImage as a ModelLoadOptions::decodeImage.
ImageDecoder textureImageDecoder();

}  // namespace glserve
