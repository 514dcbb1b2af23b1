#include "bake_cache.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <vector>

#include "baked_file.h"
#include "durable_file.h"
#include "model/model_files.h"
#include "sha256.h"

namespace glserve {
namespace {

constexpr const char* kAbsent = "absent";

// The baked file's sources still describe the files on disk (the first is the model file itself, checked by its key).
std::string changedSource(const std::vector<BakedSource>& sources, std::uint64_t maxBytes) {
    for (std::size_t i = 1; i < sources.size(); ++i) {
        const BakedSource& s = sources[i];
        std::error_code error;
        const bool exists = std::filesystem::exists(s.name, error);
        if (s.sha256 == kAbsent) {
            if (exists) return s.name + " has appeared";
            continue;
        }
        if (!exists) return s.name + " is gone";
        try {
            if (sha256Hex(readWholeFile(s.name, maxBytes)) != s.sha256) return s.name + " has changed";
        } catch (const StoreError& e) {
            return e.what();
        }
    }
    return {};
}

// What decides the model besides its bytes: where it is (its references
// resolve there) and the limits and options it is loaded under.
std::string cacheKey(const std::string& path, const std::string& fileHash, const ModelLoadOptions& o) {
    std::error_code error;
    const std::string real = std::filesystem::weakly_canonical(path, error).string();
    const ModelLimits& l = o.limits;
    Sha256 sha;
    sha.update(fileHash + "\n" + (error ? path : real) + "\n" + o.root + "\n");
    sha.update(std::to_string(l.maxFileBytes) + " " + std::to_string(l.maxTriangles) + " " + std::to_string(l.maxTextureSide) + " " +
               std::to_string(l.maxNodeDepth) + " " + std::to_string(l.maxGpuBytes) + " " + std::to_string(l.maxPrimitives) + " " +
               std::to_string(o.creaseDegrees) + " " + (o.buildLod ? "lod" : "nolod") + " " + (o.decodeImage ? "textures" : "notextures"));
    return Sha256::hex(sha.finish());
}

}  // namespace

BakeCache::BakeCache(std::string folder, std::string identity) : folder_(std::move(folder)), identity_(std::move(identity)) {
    makeFolders(folder_);
}

BakeCache::Loaded BakeCache::load(const std::string& path, const ModelLoadOptions& options) const {
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(); };
    std::string fileHash, key;
    try {
        fileHash = sha256Hex(readWholeFile(path, options.limits.maxFileBytes));
        key = cacheKey(path, fileHash, options);
    } catch (const StoreError& e) {
        throw ModelError(e.what());
    }
    const std::string baked = folder_ + "/" + key + ".bake";
    Loaded out;
    std::error_code error;
    if (!std::filesystem::exists(baked, error)) {
        out.why = "no baked file yet";
    } else {
        try {
            BakedModel cached = readBakedFile(baked, identity_, UINT64_MAX);
            out.why = changedSource(cached.sources, options.limits.maxFileBytes);
            if (out.why.empty()) {
                out.model = std::move(cached.model);
                out.fromCache = true;
                out.milliseconds = elapsed();
                return out;
            }
        } catch (const BakedFileError& e) {
            out.why = std::string(e.stale ? "stale: " : "damaged: ") + e.what();
        }
    }

    std::vector<BakedSource> sources{{path, fileHash}};
    ModelLoadOptions recording = options;
    recording.fileRead = [&sources, outer = options.fileRead](const std::string& file, const std::vector<std::uint8_t>* bytes) {
        sources.push_back({file, bytes ? sha256Hex(*bytes) : kAbsent});
        if (outer) outer(file, bytes);
    };
    out.model = loadModel(path, recording);
    try {
        writeFileDurably(baked, bakedFileBytes(out.model, sources, identity_));
    } catch (const StoreError& e) {
        out.why += std::string("; the baked file could not be written (") + e.what() + ")";
    }
    out.milliseconds = elapsed();
    return out;
}

}  // namespace glserve
