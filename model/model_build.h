// What the glTF and OBJ loaders share once they have primitives: normals, checks, bounds, hash, limits.
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "model.h"

namespace glserve::detail {

// Completes a loaded model, or throws ModelError prefixed with model.name:
// refuses a model without triangles, non-finite positions or texture
// coordinates, and one past limits.maxTriangles or maxGpuBytes; computes
// area-weighted normals where a primitive has none (said once), replaces zero
// or non-finite normals by them and normalizes the rest (said once, with the
// count); then the bounds and the content hash.
void finishModel(Model& model, const ModelLimits& limits);

// The GPU bytes of an image's float mip chain (16 bytes a texel, every level).
std::uint64_t textureGpuBytes(int width, int height);

// What a file may make its loader allocate. The sizes the file's content
// decides that a model keeps (vertices and indices once instanced, a
// texture's pixels) are charged here from counts, before the allocation they
// stand for, so that a refusal costs no more memory than the limit
// (limits.maxGpuBytes, the memory the model may need). Working lists a
// loader drops when it is done (an OBJ's v/vt/vn lists, one face's corners)
// are bounded by caps of their own instead.
class LoadBudget {
public:
    explicit LoadBudget(std::uint64_t limit) : limit_(limit) {}
    // Adds `bytes` for `what`; past the limit, throws ModelError (without the model's name) naming it.
    void charge(std::uint64_t bytes, const std::string& what);
    std::uint64_t left() const { return limit_ - used_; }

private:
    std::uint64_t limit_, used_ = 0;
};

// Makes room in `v` for `extra` more elements, charging `budget` for each
// growth of its capacity (doubling, as push_back would), so that what is
// charged is what the vector holds.
template <class T>
void reserveCharged(std::vector<T>& v, std::size_t extra, LoadBudget& budget, const char* what) {
    if (v.size() + extra <= v.capacity()) return;
    const std::size_t grown = std::max(v.size() + extra, v.capacity() * 2);
    budget.charge((grown - v.capacity()) * sizeof(T), what);
    v.reserve(grown);
}

// Decodes one texture with options.decodeImage and stores it in GL's row
// order. Its GPU bytes are charged to `budget`: the decoder is told from the
// start how many pixels are left, so that it refuses an image past them from
// its header, before decoding. ModelError (without the model's name) on failure.
ModelTexture decodeTexture(std::span<const std::uint8_t> bytes, const std::string& source,
                           const ModelLoadOptions& options, LoadBudget& budget);

}  // namespace glserve::detail
