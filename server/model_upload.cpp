#include "model_upload.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <future>

#include "bake_child.h"
#include "log.h"
#include "multipart_body.h"
#include "store/baked_file.h"
#include "store/durable_file.h"
#include "store/sha256.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
    return out;
}

std::string mediaType(std::string_view contentType) {
    std::string type = lower(contentType.substr(0, contentType.find(';')));
    type.erase(0, type.find_first_not_of(" \t"));
    type.erase(type.find_last_not_of(" \t") + 1);
    return type;
}

std::string extensionOf(std::string_view name) {
    const auto slash = name.rfind('/');
    const auto dot = name.rfind('.');
    if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
    return lower(name.substr(dot + 1));
}

std::string stemOf(const std::string& name) {
    return fs::path(name).stem().string();
}

// A folder that is removed when this goes, unless it was committed (renamed away).
struct StagedFolder {
    std::string path;
    ~StagedFolder() {
        try {
            removeTree(path);
        } catch (const StoreError& e) {
            logWarning(std::string("upload: cannot remove its staging folder: ") + e.what());
        }
    }
};

// SHA-256 over each part in name order: its name's length (8 bytes,
// little-endian), the name, its length (8 bytes, little-endian), its bytes.
std::string canonicalId(const std::string& partsFolder, std::vector<std::string> names) {
    std::sort(names.begin(), names.end());
    Sha256 sha;
    const auto putLength = [&](std::uint64_t n) {
        std::uint8_t le[8];
        for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(n >> (8 * i));
        sha.update(std::span<const std::uint8_t>(le, 8));
    };
    std::vector<std::uint8_t> block(1u << 20);
    for (const std::string& name : names) {
        const std::string path = partsFolder + "/" + name;
        putLength(name.size());
        sha.update(name);
        putLength(fs::file_size(path));
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw StoreError("cannot read the part " + name + ": " + std::strerror(errno), errno);
        for (ssize_t n; (n = ::read(fd, block.data(), block.size())) != 0;) {
            if (n < 0) {
                if (errno == EINTR) continue;
                const int error = errno;
                ::close(fd);
                throw StoreError("cannot read the part " + name + ": " + std::strerror(error), error);
            }
            sha.update(std::span<const std::uint8_t>(block.data(), static_cast<std::size_t>(n)));
        }
        ::close(fd);
    }
    return Sha256::hex(sha.finish());
}

UploadAnswer refusal(int status, std::string error) {
    UploadAnswer answer;
    answer.status = status;
    answer.error = std::move(error);
    return answer;
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

std::optional<std::string> extensionForContentType(std::string_view contentType) {
    const std::string type = mediaType(contentType);
    if (type == "model/gltf-binary") return "glb";
    if (type == "model/gltf+json") return "gltf";
    if (type == "model/obj") return "obj";
    if (type == "model/stl" || type == "model/x.stl-binary" || type == "model/x.stl-ascii" || type == "application/sla") return "stl";
    if (type == "model/x-ply" || type == "application/ply" || type == "text/plain+ply") return "ply";
    if (type == "application/x-3ds" || type == "image/x-3ds" || type == "model/x-3ds") return "3ds";
    return std::nullopt;
}

bool isModelFileName(std::string_view name) {
    const std::string ext = extensionOf(name);
    return ext == "gltf" || ext == "glb" || ext == "obj" || ext == "stl" || ext == "ply" || ext == "3ds";
}

ModelUploads::ModelUploads(ModelStore& store, ModelRegistry& registry, ModelLimits modelLimits, BakeLimits bakeLimits,
                           std::string identity)
    : store_(store), registry_(registry), modelLimits_(modelLimits), bakeLimits_(bakeLimits), identity_(std::move(identity)) {}

bool ModelUploads::BakeSlots::acquire(bool bounded) {
    std::unique_lock lock(mutex_);
    if (inUse_ >= kRunning && bounded && waiting_ >= kWaiting) return false;
    ++waiting_;
    freed_.wait(lock, [&] { return inUse_ < kRunning; });
    --waiting_;
    ++inUse_;
    return true;
}

void ModelUploads::BakeSlots::release() {
    {
        std::lock_guard lock(mutex_);
        --inUse_;
    }
    freed_.notify_one();
}

nlohmann::json ModelUploads::entryOf(const StoredModel& stored) {
    nlohmann::json meta = nlohmann::json::parse(stored.metadata, nullptr, false);
    nlohmann::json entry = meta.is_object() && meta.contains("entry") ? meta["entry"] : nlohmann::json::object();
    entry["id"] = stored.id;
    entry["stored_bytes"] = stored.bytes;
    return entry;
}

UploadAnswer ModelUploads::upload(BodyFile& body, std::string_view contentType, const std::string& filename, const std::string& label) {
    StagedFolder staged{store_.temporaryPath("stage")};
    const std::string parts = staged.path + "/parts";
    makeFolders(parts);
    std::vector<std::string> names;
    std::string modelLabel = label;
    try {
        if (const auto boundary = multipartBoundary(contentType)) {
            const MultipartContents contents = splitMultipart(body.path(), *boundary, parts);
            for (const UploadPart& part : contents.files) names.push_back(part.name);
            if (modelLabel.empty()) modelLabel = contents.label;
        } else {
            const auto typed = extensionForContentType(contentType);
            const bool octets = mediaType(contentType) == "application/octet-stream";
            if (!typed && !octets)
                return refusal(415, "Content-Type \"" + std::string(contentType) +
                                        "\" is not a model type: send model/gltf-binary, model/gltf+json, model/obj, model/stl, "
                                        "model/x-ply, application/x-3ds, application/octet-stream with ?filename=, or "
                                        "multipart/form-data with the model and its files");
            if (octets && filename.empty())
                return refusal(400, "application/octet-stream needs ?filename=NAME with the model's extension (.glb, .obj, ...)");
            const std::string name = filename.empty() ? "model." + *typed : filename;
            if (const std::string why = uploadPartNameError(name); !why.empty())
                return refusal(400, "filename \"" + name + "\" is refused: " + why);
            if (typed && extensionOf(name) != *typed)
                return refusal(400, "filename \"" + name + "\" does not end in ." + *typed + " as Content-Type " +
                                        mediaType(contentType) + " says");
            makeFolders(fs::path(parts + "/" + name).parent_path().string());
            if (::rename(body.path().c_str(), (parts + "/" + name).c_str()) != 0)
                throw StoreError("cannot move the upload into place: " + std::string(std::strerror(errno)), errno);
            body.release();
            names.push_back(name);
        }
    } catch (const MultipartError& e) {
        return refusal(400, std::string("multipart body refused: ") + e.what());
    }
    return store(staged.path, names, modelLabel);
}

UploadAnswer ModelUploads::store(const std::string& staged, const std::vector<std::string>& partNames, const std::string& label) {
    std::vector<std::string> models;
    for (const auto& n : partNames)
        if (isModelFileName(n)) models.push_back(n);
    if (models.empty())
        return refusal(422, "no model file among the parts (" + joined(partNames) + "): one .gltf, .glb, .obj, .stl, .ply or .3ds");
    if (models.size() > 1) return refusal(422, "several model files (" + joined(models) + "): upload one model at a time");
    const std::string main = models.front();
    const std::string id = canonicalId(staged + "/parts", partNames);

    if (const auto stored = store_.find(id)) {
        UploadAnswer answer{200, {}, id, entryOf(*stored)};
        return answer;
    }
    // One bake per id at a time in this process; another replica's is settled by the rename.
    std::promise<UploadAnswer> promise;
    {
        std::unique_lock lock(inFlightMutex_);
        if (const auto it = inFlight_.find(id); it != inFlight_.end()) {
            auto pending = it->second;
            lock.unlock();
            UploadAnswer answer = pending.get();
            if (answer.status == 201) answer.status = 200;
            return answer;
        }
        inFlight_[id] = promise.get_future().share();
    }
    UploadAnswer answer;
    try {
        answer = [&]() -> UploadAnswer {
            const std::uint64_t partBytes = treeBytes(staged + "/parts");
            const std::uint64_t used = store_.usedBytes();
            if (used + partBytes > store_.maxBytes())
                return refusal(507, "the store holds " + std::to_string(used) + " of its " + std::to_string(store_.maxBytes()) +
                                        " bytes (--max-store-bytes); this upload needs " + std::to_string(partBytes) + " more");
            if (!slots_.acquire(true))
                return refusal(503, std::to_string(BakeSlots::kRunning) + " uploads are baking and " +
                                        std::to_string(BakeSlots::kWaiting) + " waiting; retry shortly");
            BakeOutcome baked;
            try {
                baked = bakeInChild(staged + "/parts", main, staged + "/model.bake", modelLimits_, bakeLimits_);
            } catch (...) {
                slots_.release();
                throw;
            }
            slots_.release();
            if (!baked.ok) {
                logWarning("upload " + id + " (" + main + ") refused: " + baked.error);
                return refusal(422, baked.error.find(main) == std::string::npos ? main + ": " + baked.error : baked.error);
            }
            auto model = std::make_shared<const Model>(readBakedFile(staged + "/model.bake", identity_, UINT64_MAX).model);
            const std::string shownName = label.empty() ? stemOf(main) : label;
            nlohmann::json entry = modelEntryJson(shownName, *model);
            nlohmann::json partList = nlohmann::json::array();
            std::vector<std::string> sorted = partNames;
            std::sort(sorted.begin(), sorted.end());
            for (const auto& n : sorted) partList.push_back({{"name", n}, {"bytes", fs::file_size(staged + "/parts/" + n)}});
            const nlohmann::json meta = {{"id", id}, {"label", label}, {"main", main}, {"parts", partList}, {"entry", entry}};
            const std::string metaText = meta.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
            writeFileDurably(staged + "/meta.json", std::span(reinterpret_cast<const std::uint8_t*>(metaText.data()), metaText.size()));
            const std::uint64_t total = treeBytes(staged);
            const std::uint64_t usedNow = store_.usedBytes();
            if (usedNow + total > store_.maxBytes())
                return refusal(507, "the store holds " + std::to_string(usedNow) + " of its " + std::to_string(store_.maxBytes()) +
                                        " bytes (--max-store-bytes); this model needs " + std::to_string(total) + " with its baked file");
            const bool created = store_.commit(staged, id);
            const auto stored = store_.find(id);
            registry_.adopt(id, model);
            logInfo("upload " + id + " (" + main + ", " + std::to_string(partNames.size()) + " part(s)) " +
                    (created ? "stored" : "was stored meanwhile by another upload") + "; baked in " +
                    std::to_string(static_cast<long long>(baked.milliseconds)) + " ms");
            return UploadAnswer{created ? 201 : 200, {}, id, stored ? entryOf(*stored) : entry};
        }();
    } catch (...) {
        promise.set_exception(std::current_exception());
        std::lock_guard lock(inFlightMutex_);
        inFlight_.erase(id);
        throw;
    }
    promise.set_value(answer);
    std::lock_guard lock(inFlightMutex_);
    inFlight_.erase(id);
    return answer;
}

void ModelUploads::rebake(const std::string& id) {
    const auto stored = store_.find(id);
    if (!stored) throw ModelError("model " + id + " is no longer stored");
    const nlohmann::json meta = nlohmann::json::parse(stored->metadata, nullptr, false);
    if (!meta.is_object() || !meta.contains("main") || !meta["main"].is_string())
        throw ModelError("model " + id + ": its metadata names no model file");
    const std::string temporary = store_.temporaryPath("rebake");
    slots_.acquire(false);
    BakeOutcome baked;
    try {
        baked = bakeInChild(store_.partsOf(id), meta["main"].get<std::string>(), temporary, modelLimits_, bakeLimits_);
    } catch (...) {
        slots_.release();
        throw;
    }
    slots_.release();
    if (!baked.ok) {
        ::unlink(temporary.c_str());
        throw ModelError("model " + id + " cannot be baked again: " + baked.error);
    }
    if (::rename(temporary.c_str(), store_.bakedPathOf(id).c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary.c_str());
        throw ModelError("model " + id + ": cannot replace its baked file: " + std::strerror(error));
    }
    fsyncPath(store_.folderOf(id));
    logInfo("model " + id + ": baked again in " + std::to_string(static_cast<long long>(baked.milliseconds)) + " ms");
}

}  // namespace glserve
