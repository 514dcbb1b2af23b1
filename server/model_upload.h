// POST /models: an upload's body (already on disk) into parts, its id, its bake in a child process, and into the store whole.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "model_registry.h"
#include "request_body.h"
#include "store/model_store.h"

namespace glserve {

// The model file extension a Content-Type stands for ("glb" for
// model/gltf-binary), or nullopt when it names none; application/octet-stream
// and multipart/form-data name none (their file names say).
std::optional<std::string> extensionForContentType(std::string_view contentType);

// Whether `name` ends in a model file extension (.gltf .glb .obj .stl .ply .3ds, any case).
bool isModelFileName(std::string_view name);

// What one upload came to, for its HTTP answer.
struct UploadAnswer {
    int status = 500;      // 201 stored now, 200 stored before, else the refusal's
    std::string error;     // when refused
    std::string id;
    nlohmann::json entry;  // the model's entry, as GET /models lists it
};

class ModelUploads {
public:
    ModelUploads(ModelStore& store, ModelRegistry& registry, ModelLimits modelLimits, BakeLimits bakeLimits, std::string identity);

    // The body in `body` (streamed there by the edge; taken over here),
    // typed by `contentType` (a model type, or application/octet-stream with
    // `filename`, or multipart/form-data of several files), labelled `label`.
    UploadAnswer upload(BodyFile& body, std::string_view contentType, const std::string& filename, const std::string& label);

    // A fresh path in the store's tmp/ for an upload's body (the edge streams it there).
    std::string temporaryBodyPath() const { return store_.temporaryPath("upload"); }

    // Bakes a stored model again from its parts, replacing its baked file (ModelRegistry::Rebake).
    void rebake(const std::string& id);

    // The entry of a stored model from its metadata, without loading it.
    static nlohmann::json entryOf(const StoredModel& stored);

private:
    UploadAnswer store(const std::string& staged, const std::vector<std::string>& partNames, const std::string& label);
    // At most two bakes at once (each may take a core); a few more wait their
    // turn, each holding a handler thread, and past them an upload is 503.
    class BakeSlots {
    public:
        static constexpr int kRunning = 2, kWaiting = 4;
        // False when kWaiting are waiting already (with `bounded`; a re-bake always waits).
        bool acquire(bool bounded);
        void release();

    private:
        std::mutex mutex_;
        std::condition_variable freed_;
        int inUse_ = 0, waiting_ = 0;
    };

    ModelStore& store_;
    ModelRegistry& registry_;
    ModelLimits modelLimits_;
    BakeLimits bakeLimits_;
    std::string identity_;
    BakeSlots slots_;
    // Uploads of one id at once: the first bakes and stores, the others wait for it and answer what it stored.
    std::mutex inFlightMutex_;
    std::map<std::string, std::shared_future<UploadAnswer>> inFlight_;
};

}  // namespace glserve
