#include "jpeg_codec.h"

#include <memory>

#include <turbojpeg.h>

namespace glserve {
namespace {

struct TjDestroy {
    void operator()(void* handle) const { tjDestroy(handle); }
};
using TjHandle = std::unique_ptr<void, TjDestroy>;

std::string tjMessage(void* handle) { return tjGetErrorStr2(handle); }

// One compressor per thread: tjInitCompress allocates libjpeg's whole state,
// which costs more than a small frame's encode.
void* threadCompressor() {
    thread_local TjHandle handle{tjInitCompress()};
    if (!handle) throw JpegError(std::string("jpeg: cannot create a compressor: ") + tjGetErrorStr2(nullptr));
    return handle.get();
}

int tjSubsampling(ChromaSubsampling s) { return s == ChromaSubsampling::S444 ? TJSAMP_444 : TJSAMP_420; }

}  // namespace

std::optional<ChromaSubsampling> parseChromaSubsampling(std::string_view name) {
    if (name == "420") return ChromaSubsampling::S420;
    if (name == "444") return ChromaSubsampling::S444;
    return std::nullopt;
}

std::string_view chromaSubsamplingName(ChromaSubsampling subsampling) {
    return subsampling == ChromaSubsampling::S444 ? "444" : "420";
}

bool looksLikeJpeg(std::string_view bytes) {
    return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
           static_cast<unsigned char>(bytes[1]) == 0xD8 && static_cast<unsigned char>(bytes[2]) == 0xFF;
}

std::string encodeJpeg(const Image& image, const JpegOptions& options) {
    if (options.quality < 1 || options.quality > 100)
        throw JpegError("jpeg: quality " + std::to_string(options.quality) + " is outside 1..100");
    if (image.width <= 0 || image.height <= 0 || (image.channels != 3 && image.channels != 4))
        throw JpegError("jpeg: cannot encode a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                        " image with " + std::to_string(image.channels) + " channels");
    void* handle = threadCompressor();
    // libjpeg-turbo reads the rows in storage order; TJFLAG_BOTTOMUP says
    // the first stored row is the bottom one, so a GL readback is never flipped.
    const int flags = (image.bottomUp ? TJFLAG_BOTTOMUP : 0) | TJFLAG_NOREALLOC;
    const int pixelFormat = image.channels == 4 ? TJPF_RGBX : TJPF_RGB;
    const int subsampling = tjSubsampling(options.subsampling);
    std::string out(tjBufSize(image.width, image.height, subsampling), '\0');
    auto* dst = reinterpret_cast<unsigned char*>(out.data());
    unsigned long size = out.size();
    if (tjCompress2(handle, image.pixels.data(), image.width, static_cast<int>(image.rowBytes()), image.height,
                    pixelFormat, &dst, &size, subsampling, options.quality, flags) != 0)
        throw JpegError("jpeg: encoding failed: " + tjMessage(handle));
    out.resize(size);
    return out;
}

Image decodeJpeg(std::string_view bytes, int maxSide, std::uint64_t maxPixels) {
    TjHandle handle{tjInitDecompress()};
    if (!handle) throw JpegError(std::string("jpeg: cannot create a decompressor: ") + tjGetErrorStr2(nullptr));
    if (!looksLikeJpeg(bytes)) throw JpegError("jpeg: not a JPEG file (no SOI marker)");
    const auto* src = reinterpret_cast<const unsigned char*>(bytes.data());
    int width = 0, height = 0, subsampling = 0, colorspace = 0;
    if (tjDecompressHeader3(handle.get(), src, bytes.size(), &width, &height, &subsampling, &colorspace) != 0)
        throw JpegError("jpeg: unreadable header: " + tjMessage(handle.get()));
    if (width <= 0 || height <= 0 || width > maxSide || height > maxSide)
        throw JpegError("jpeg: " + std::to_string(width) + "x" + std::to_string(height) +
                        " is larger than the limit of " + std::to_string(maxSide) + " per side");
    if (std::uint64_t(width) * std::uint64_t(height) > maxPixels)
        throw JpegError("jpeg: " + std::to_string(width) + "x" + std::to_string(height) + " pixels, over the " +
                        std::to_string(maxPixels) + " the memory limit leaves");
    Image image(width, height, 4);
    // LIMITSCANS refuses progressive files with hundreds of scans, a known
    // way to make a small file cost minutes of decoding.
    if (tjDecompress2(handle.get(), src, bytes.size(), image.pixels.data(), width, static_cast<int>(image.rowBytes()),
                      height, TJPF_RGBA, TJFLAG_LIMITSCANS | TJFLAG_STOPONWARNING) != 0)
        throw JpegError("jpeg: cannot decode: " + tjMessage(handle.get()));
    return image;
}

}  // namespace glserve
