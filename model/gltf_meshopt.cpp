#include "gltf_meshopt.h"

#include <tiny_gltf.h>

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "model.h"

namespace glserve::detail {
namespace {

enum class Mode { attributes, triangles, indices };
enum class Filter { none, octahedral, quaternion, exponential };

// One view's EXT_meshopt_compression object, its fields checked against what
// the decoders accept.
struct CompressedView {
    std::size_t buffer = 0;
    std::uint64_t byteOffset = 0;
    std::uint64_t byteLength = 0;
    std::uint64_t byteStride = 0;
    std::uint64_t count = 0;
    Mode mode = Mode::attributes;
    Filter filter = Filter::none;
};

std::optional<std::uint64_t> unsignedField(const tinygltf::Value& object, const char* key) {
    if (!object.Has(key)) return std::nullopt;
    const tinygltf::Value& v = object.Get(key);
    if (v.IsInt()) {
        const int i = v.Get<int>();
        if (i < 0) return std::nullopt;
        return static_cast<std::uint64_t>(i);
    }
    if (v.IsReal()) {
        const double d = v.Get<double>();
        if (!(d >= 0 && d <= 9007199254740992.0) || std::floor(d) != d) return std::nullopt;
        return static_cast<std::uint64_t>(d);
    }
    return std::nullopt;
}

std::string stringField(const tinygltf::Value& object, const char* key) {
    if (!object.Has(key) || !object.Get(key).IsString()) return {};
    return object.Get(key).Get<std::string>();
}

class ViewDecoder {
public:
    ViewDecoder(tinygltf::Model& gltf, std::string name) : gltf_(gltf), name_(std::move(name)) {}

    void noteFallbacks(const std::vector<FallbackBuffer>& fallbacks, std::uint64_t maxBytes) {
        maxBytes_ = maxBytes;
        declared_.assign(gltf_.buffers.size(), kNotFallback);
        for (const FallbackBuffer& f : fallbacks)
            if (f.index < gltf_.buffers.size()) {
                declared_[f.index] = f.byteLength;
                gltf_.buffers[f.index].data.clear();  // the placeholder byte
            }
    }

    void decodeAll() {
        for (std::size_t i = 0; i < gltf_.bufferViews.size(); ++i) {
            const auto it = gltf_.bufferViews[i].extensions.find("EXT_meshopt_compression");
            if (it != gltf_.bufferViews[i].extensions.end()) decode(i, it->second);
        }
    }

private:
    ModelError fail(std::size_t view, const std::string& what) const {
        return ModelError(name_ + ": bufferView " + std::to_string(view) + " (EXT_meshopt_compression): " + what);
    }

    bool isFallback(std::size_t buffer) const { return declared_[buffer] != kNotFallback; }

    // A fallback buffer gets its declared length when a view first decodes into it (one no
    // view names costs nothing), charged against the bytes all of them may take.
    void sizeOnFirstUse(std::size_t view, std::size_t buffer) {
        if (!isFallback(buffer) || sized_.count(buffer)) return;
        const std::uint64_t length = declared_[buffer];
        if (length > maxBytes_ - charged_)
            throw fail(view, "fallback buffers declare more than " + std::to_string(maxBytes_) + " bytes in all (buffer " +
                                 std::to_string(buffer) + ": " + std::to_string(length) + ")");
        charged_ += length;
        gltf_.buffers[buffer].data.assign(static_cast<std::size_t>(length), 0);
        sized_.insert(buffer);
    }

    CompressedView read(std::size_t view, const tinygltf::Value& e) const {
        if (!e.IsObject()) throw fail(view, "the extension is not an object");
        CompressedView c;
        const auto buffer = unsignedField(e, "buffer");
        const auto byteLength = unsignedField(e, "byteLength");
        const auto byteStride = unsignedField(e, "byteStride");
        const auto count = unsignedField(e, "count");
        if (!buffer || !byteLength || !byteStride || !count)
            throw fail(view, "buffer, byteLength, byteStride and count must each be an unsigned integer");
        if (*buffer >= gltf_.buffers.size()) throw fail(view, "buffer " + std::to_string(*buffer) + " does not exist");
        c.buffer = static_cast<std::size_t>(*buffer);
        const auto byteOffset = unsignedField(e, "byteOffset");
        if (e.Has("byteOffset") && !byteOffset) throw fail(view, "byteOffset must be an unsigned integer");
        c.byteOffset = byteOffset.value_or(0);
        c.byteLength = *byteLength;
        c.byteStride = *byteStride;
        c.count = *count;
        const std::string mode = stringField(e, "mode");
        if (mode == "ATTRIBUTES") c.mode = Mode::attributes;
        else if (mode == "TRIANGLES") c.mode = Mode::triangles;
        else if (mode == "INDICES") c.mode = Mode::indices;
        else throw fail(view, "mode \"" + mode + "\" is not ATTRIBUTES, TRIANGLES or INDICES");
        const std::string filter = e.Has("filter") ? stringField(e, "filter") : "NONE";
        if (filter == "NONE") c.filter = Filter::none;
        else if (filter == "OCTAHEDRAL") c.filter = Filter::octahedral;
        else if (filter == "QUATERNION") c.filter = Filter::quaternion;
        else if (filter == "EXPONENTIAL") c.filter = Filter::exponential;
        else throw fail(view, "filter \"" + filter + "\" is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL");
        checkShape(view, c);
        return c;
    }

    // meshoptimizer asserts these (and Debian keeps its asserts): refuse first.
    void checkShape(std::size_t view, const CompressedView& c) const {
        const auto stride = std::to_string(c.byteStride);
        if (c.mode == Mode::attributes) {
            if (c.byteStride == 0 || c.byteStride > 256 || c.byteStride % 4 != 0)
                throw fail(view, "byteStride " + stride + " of ATTRIBUTES is not a multiple of 4 in 4..256");
        } else {
            if (c.byteStride != 2 && c.byteStride != 4) throw fail(view, "byteStride " + stride + " of indices is not 2 or 4");
            if (c.filter != Filter::none) throw fail(view, "a filter applies to ATTRIBUTES only");
        }
        if (c.mode == Mode::triangles && c.count % 3 != 0)
            throw fail(view, "TRIANGLES count " + std::to_string(c.count) + " is not a multiple of 3");
        if (c.filter == Filter::octahedral && c.byteStride != 4 && c.byteStride != 8)
            throw fail(view, "OCTAHEDRAL needs byteStride 4 or 8, not " + stride);
        if (c.filter == Filter::quaternion && c.byteStride != 8)
            throw fail(view, "QUATERNION needs byteStride 8, not " + stride);
    }

    void decode(std::size_t view, const tinygltf::Value& extension) {
        const CompressedView c = read(view, extension);
        if (isFallback(c.buffer)) throw fail(view, "its compressed bytes are in fallback buffer " + std::to_string(c.buffer));
        const std::vector<unsigned char>& source = gltf_.buffers[c.buffer].data;
        if (c.byteOffset > source.size() || c.byteLength > source.size() - c.byteOffset)
            throw fail(view, "compressed bytes " + std::to_string(c.byteOffset) + ".." +
                                 std::to_string(c.byteOffset + c.byteLength) + " run past the end of buffer " +
                                 std::to_string(c.buffer) + " (" + std::to_string(source.size()) + " bytes)");
        const tinygltf::BufferView& v = gltf_.bufferViews[view];
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= gltf_.buffers.size())
            throw fail(view, "buffer " + std::to_string(v.buffer) + " does not exist");
        sizeOnFirstUse(view, static_cast<std::size_t>(v.buffer));
        std::vector<unsigned char>& target = gltf_.buffers[static_cast<std::size_t>(v.buffer)].data;
        if (v.byteOffset > target.size() || v.byteLength > target.size() - v.byteOffset)
            throw fail(view, "its bytes run past the end of buffer " + std::to_string(v.buffer));
        // count <= byteLength (each element is at least 2 bytes), so the product cannot overflow.
        if (c.count > v.byteLength || c.count * c.byteStride > v.byteLength)
            throw fail(view, std::to_string(c.count) + " elements of " + std::to_string(c.byteStride) +
                                 " bytes do not fit the view's " + std::to_string(v.byteLength) + " bytes");
        if (&source == &target && v.byteOffset < c.byteOffset + c.byteLength && c.byteOffset < v.byteOffset + v.byteLength)
            throw fail(view, "its compressed and decoded bytes overlap");
        unsigned char* out = target.data() + v.byteOffset;
        const unsigned char* in = source.data() + c.byteOffset;
        const auto count = static_cast<std::size_t>(c.count);
        const auto stride = static_cast<std::size_t>(c.byteStride);
        const auto length = static_cast<std::size_t>(c.byteLength);
        int rc = 0;
        switch (c.mode) {
            case Mode::attributes: rc = meshopt_decodeVertexBuffer(out, count, stride, in, length); break;
            case Mode::triangles: rc = meshopt_decodeIndexBuffer(out, count, stride, in, length); break;
            case Mode::indices: rc = meshopt_decodeIndexSequence(out, count, stride, in, length); break;
        }
        if (rc != 0) throw fail(view, "the compressed stream is malformed (meshoptimizer's decoder returned " +
                                          std::to_string(rc) + ")");
        switch (c.filter) {
            case Filter::none: break;
            case Filter::octahedral: meshopt_decodeFilterOct(out, count, stride); break;
            case Filter::quaternion: meshopt_decodeFilterQuat(out, count, stride); break;
            case Filter::exponential: meshopt_decodeFilterExp(out, count, stride); break;
        }
    }

    static constexpr std::uint64_t kNotFallback = UINT64_MAX;

    tinygltf::Model& gltf_;
    std::string name_;
    std::vector<std::uint64_t> declared_;  // by buffer: a fallback's declared length, else kNotFallback
    std::set<std::size_t> sized_;          // fallback buffers given their length
    std::uint64_t maxBytes_ = 0, charged_ = 0;
};

}  // namespace

void decodeMeshoptViews(tinygltf::Model& gltf, const std::vector<FallbackBuffer>& fallbacks, std::uint64_t maxBytes,
                        const std::string& name) {
    ViewDecoder decoder(gltf, name);
    decoder.noteFallbacks(fallbacks, maxBytes);
    decoder.decodeAll();
}

}  // namespace glserve::detail
