#include "merge_primitives.h"

#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "model.h"

namespace glserve {
namespace {

void append(Primitive& into, const Primitive& from) {
    if (into.positions.size() + from.positions.size() > UINT32_MAX)
        throw ModelError("primitives of one material hold more than 2^32 vertices together");
    const auto base = static_cast<std::uint32_t>(into.positions.size());
    into.positions.insert(into.positions.end(), from.positions.begin(), from.positions.end());
    into.normals.insert(into.normals.end(), from.normals.begin(), from.normals.end());
    into.texCoords.insert(into.texCoords.end(), from.texCoords.begin(), from.texCoords.end());
    into.colors.insert(into.colors.end(), from.colors.begin(), from.colors.end());
    into.indices.reserve(into.indices.size() + from.indices.size());
    for (const std::uint32_t i : from.indices) into.indices.push_back(base + i);
}

}  // namespace

std::size_t mergeByMaterial(Model& model) {
    using Key = std::tuple<std::uint32_t, bool, bool>;  // material, has texture coordinates, has colours
    std::map<Key, std::size_t> first;                    // -> index in `kept`
    std::vector<Primitive> kept;
    kept.reserve(model.primitives.size());
    for (Primitive& p : model.primitives) {
        const Key key{p.material, !p.texCoords.empty(), !p.colors.empty()};
        const auto [it, inserted] = first.try_emplace(key, kept.size());
        if (inserted) kept.push_back(std::move(p));
        else append(kept[it->second], p);
    }
    const std::size_t joined = model.primitives.size() - kept.size();
    model.primitives = std::move(kept);
    return joined;
}

}  // namespace glserve
