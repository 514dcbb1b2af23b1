// The baked model file: a versioned, checksummed wrapper around model_codec's bytes, with the files it was baked from.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/model.h"

namespace glserve {

// The layout's version: bumped whenever this file's framing or model_codec's
// payload changes. The build's identity (kRenderVersion: the sources and
// flags that decide a frame) is checked beside it, so a build that bakes or
// draws differently re-bakes rather than trusting an old file.
constexpr std::uint32_t kBakedFormatVersion = 3;

// One file a model was baked from: its name (an upload's part, or a path
// below the --models folder) and its SHA-256 in hex ("absent": the model
// named it and it was not there).
struct BakedSource {
    std::string name;
    std::string sha256;
};

struct BakedModel {
    Model model;
    std::vector<BakedSource> sources;
};

// Why a baked file cannot be used: `stale` when it is whole but from another
// format version or build (re-bake quietly); otherwise it is damaged (a short
// file, a checksum that does not match, a payload that does not decode).
struct BakedFileError : std::runtime_error {
    BakedFileError(const std::string& message, bool isStale) : std::runtime_error(message), stale(isStale) {}
    bool stale = false;
};

// "GLSBAKE\n", the version, the identity, then the SHA-256 of and the bytes of the sources and the model.
std::vector<std::uint8_t> bakedFileBytes(const Model& model, const std::vector<BakedSource>& sources,
                                         std::string_view buildIdentity);

// Throws BakedFileError; `name` is for messages.
BakedModel parseBakedFile(std::span<const std::uint8_t> bytes, std::string_view buildIdentity, const std::string& name);

// Reads and parses `path` (at most maxBytes); a file that cannot be read is a BakedFileError too.
BakedModel readBakedFile(const std::string& path, std::string_view buildIdentity, std::uint64_t maxBytes);

}  // namespace glserve
