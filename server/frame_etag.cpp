#include "frame_etag.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "render_version.h"

namespace glserve {
namespace {

// FNV-1a, 64 bits, over the exact bits of every field (no decimal rounding).
class Hasher {
public:
    void bytes(const void* data, std::size_t length) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < length; ++i) {
            hash_ ^= p[i];
            hash_ *= 0x100000001b3ull;
        }
    }
    void number(double v) { bytes(&v, sizeof v); }
    void integer(long long v) { bytes(&v, sizeof v); }
    void vec(const glm::dvec3& v) {
        number(v.x);
        number(v.y);
        number(v.z);
    }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = 0xcbf29ce484222325ull;
};


}  // namespace

std::string frameETag(const RenderRequest& r, const View& view, std::string_view rendererIdentity, std::uint64_t modelHash) {
    Hasher h;
    // What draws and encodes the frame: every source that decides its bytes (kRenderVersion), hashed at build time.
    h.bytes(kRenderVersion.data(), kRenderVersion.size());
    h.bytes(rendererIdentity.data(), rendererIdentity.size());
    h.bytes(&modelHash, sizeof modelHash);
    h.integer(r.width);
    h.integer(r.height);
    for (double q : {view.orientation.w, view.orientation.x, view.orientation.y, view.orientation.z, view.distance,
                     view.fovDegrees, view.offset.x, view.offset.y})
        h.number(q);
    for (const glm::dvec3& v : {r.light.position, r.light.ambient, r.light.diffuse, r.light.specular, r.material.ambient,
                                r.material.diffuse, r.material.specular, r.background})
        h.vec(v);
    h.number(r.material.shininess);
    h.number(r.lod.maxPixelError);
    h.integer(r.lod.level);
    for (long long e : {static_cast<long long>(r.texture), static_cast<long long>(r.shading), static_cast<long long>(r.filter),
                        static_cast<long long>(r.msaa), static_cast<long long>(r.antialiasing),
                        static_cast<long long>(r.png.level),
                        static_cast<long long>(r.png.filter), static_cast<long long>(r.png.engine),
                        static_cast<long long>(r.png.dropOpaqueAlpha), static_cast<long long>(r.format),
                        static_cast<long long>(r.jpeg.quality), static_cast<long long>(r.jpeg.subsampling),
                        static_cast<long long>(r.textureFromModel), static_cast<long long>(r.textureGiven),
                        static_cast<long long>(r.materialGiven)})
        h.integer(e);
    char text[24];
    std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(h.value()));
    return text;
}

bool ifNoneMatchHits(std::string_view header, std::string_view etag) {
    std::size_t start = 0;
    while (start < header.size()) {
        std::size_t end = header.find(',', start);
        if (end == std::string_view::npos) end = header.size();
        std::string_view tag = header.substr(start, end - start);
        while (!tag.empty() && tag.front() == ' ') tag.remove_prefix(1);
        while (!tag.empty() && tag.back() == ' ') tag.remove_suffix(1);
        if (tag == "*" || tag == etag) return true;
        start = end + 1;
    }
    return false;
}

}  // namespace glserve
