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

}  // namespace

BakeCache::BakeCache(std::string folder, std::string identity) : folder_(std::move(folder)), identity_(std::move(identity)) {
    makeFolders(folder_);
}

BakeCache::Loaded BakeCache::load(const std::string& path, const ModelLoadOptions& options) const {
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(); };
    std::string key;
    try {
        key = sha256Hex(readWholeFile(path, options.limits.maxFileBytes));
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
                cached.model.name = path;  // the name it was baked under may be another path to the same bytes
                out.model = std::move(cached.model);
                out.fromCache = true;
                out.milliseconds = elapsed();
                return out;
            }
        } catch (const BakedFileError& e) {
            out.why = std::string(e.stale ? "stale: " : "damaged: ") + e.what();
        }
    }

    std::vector<BakedSource> sources{{path, key}};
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
