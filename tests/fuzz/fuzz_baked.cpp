// libFuzzer target: the baked model's decoder (model/model_codec), which must refuse a damaged
// payload or give a model whose every index stays inside its arrays. The checksum would stop a
// mutation before the decoder, so an input that is a whole baked file is fuzzed past its header:
// seeds are files `glserve bake` wrote (scripts/fuzz.sh), mutations land in the model's bytes.
// A decoded model is then walked the way drawing walks it: the BVH's queries, every level's
// feature edges, every cluster's range.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "model/feature_edges.h"
#include "model/model_codec.h"

namespace {

// The payload of a baked file (store/baked_file.h's layout), or the input itself when it is not one.
std::span<const std::uint8_t> payloadOf(std::span<const std::uint8_t> in) {
    if (in.size() < 8 || std::memcmp(in.data(), "GLSBAKE\n", 8) != 0) return in;
    std::size_t at = 12;  // magic, version
    const auto u32 = [&](std::size_t p) { std::uint32_t v = 0; std::memcpy(&v, in.data() + p, 4); return v; };
    if (in.size() < at + 4) return {};
    at += 4 + u32(at);           // identity
    at += 8 + 32;                // body length, SHA-256
    if (in.size() < at + 4) return {};
    const std::uint32_t sources = u32(at);
    at += 4;
    for (std::uint32_t i = 0; i < sources * 2; ++i) {
        if (in.size() < at + 4) return {};
        at += 4 + u32(at);
    }
    at += 8;                     // the model's length
    return at <= in.size() ? in.subspan(at) : std::span<const std::uint8_t>();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const glserve::Model m = glserve::decodeModel(payloadOf({data, size}), "fuzz.bake");
        volatile double sink = m.surface.distance(glm::dvec3(0, 0, 3)) + m.surface.distanceLowerBound(glm::dvec3(1, 2, 3)) +
                               m.surface.closest(glm::dvec3(-1, 0, 0), glm::dvec3(1, 0, 0), 10.0).distance;
        (void)sink;
        for (const glserve::Primitive& p : m.primitives) {
            const auto within = [&](const std::vector<glserve::Cluster>& clusters, const std::vector<std::uint32_t>& indices) {
                for (const glserve::Cluster& c : clusters)
                    for (std::uint32_t i = c.firstIndex; i < c.firstIndex + c.indexCount; ++i)
                        if (indices[i] >= p.positions.size()) __builtin_trap();
            };
            within(p.clusters, p.indices);
            for (const glserve::LodLevel& lod : p.lods) within(lod.clusters, lod.indices);
            if (!p.edges) continue;
            for (std::size_t level = 0; level < p.edges->levelCount(); ++level) {
                glserve::EdgeLines lines;
                p.edges->appendVisible(level, glm::dvec3(0, 0, 5), level % 2 == 0, lines);
            }
        }
    } catch (const glserve::ModelError&) {
    }
    return 0;
}
