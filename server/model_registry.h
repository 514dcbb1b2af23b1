// Every model a request may name: the catalog's (the house, --models; in memory all along) and the store's uploads (read from their baked files on first use, the least recently used let go past a budget).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "model_catalog.h"
#include "store/model_store.h"

namespace glserve {

class ModelRegistry {
public:
    using Clock = std::chrono::steady_clock;
    // Writes a stored model's baked file again from its parts (its own was
    // stale or damaged); throws ModelError with the reason when it cannot.
    using Rebake = std::function<void(const std::string& id)>;

    // `store` may be null (--store none); `budgetBytes` bounds the uploads
    // held in memory together (Model::gpuBytes; the one being used may pass it).
    ModelRegistry(const ModelCatalog& catalog, const ModelStore* store, std::string identity, std::uint64_t budgetBytes);
    void setRebake(Rebake rebake) { rebake_ = std::move(rebake); }

    struct Found {
        int index = -1;                       // the renderer's model (FrameSpec::model): 0, the house, or -1 for an upload
        std::shared_ptr<const Model> stored;  // the model made resident on first use (FrameSpec::stored): every one but the house
        const Model* model = nullptr;         // either way
        std::string id;                       // the upload's id
        double loadMs = 0.0;                  // what this request waited for its baked file (0: in memory)
        bool waitedForAnother = false;        // another request was loading it; this one waited for that load
    };
    struct LoadTimeout : std::runtime_error {
        using std::runtime_error::runtime_error;
    };
    // A catalog name, or a stored model's id: nullopt when neither (an id
    // another replica stored is found in the store; one deleted there is gone
    // here too). A cold upload is read now, within `deadline` (LoadTimeout
    // past it); a second request for it waits for that read. Throws ModelError
    // when its baked file and its re-bake both fail.
    std::optional<Found> find(const std::string& nameOrId, Clock::time_point deadline);

    // A model just stored (or found stored by another upload): in memory at once.
    void adopt(const std::string& id, std::shared_ptr<const Model> model);
    void forget(const std::string& id);

    std::size_t loadedCount() const;
    std::uint64_t loadedBytes() const;
    const ModelCatalog& catalog() const { return catalog_; }
    const ModelStore* store() const { return store_; }

private:
    struct Slot {
        std::shared_future<std::shared_ptr<const Model>> pending;  // valid while it is being read
        std::shared_ptr<const Model> model;
        std::uint64_t bytes = 0;
        std::list<std::string>::iterator recent;  // into recent_, when loaded
    };
    std::shared_ptr<const Model> read(const std::string& id) const;
    // With the lock held: lets go of the least recently used past the budget, `keep` aside.
    void trim(const std::string& keep);
    void insertLoaded(const std::string& id, std::shared_ptr<const Model> model);

    const ModelCatalog& catalog_;
    std::vector<std::shared_ptr<const Model>> catalogModels_;  // by catalog index
    const ModelStore* store_;
    std::string identity_;
    std::uint64_t budget_;
    Rebake rebake_;
    mutable std::mutex mutex_;
    std::map<std::string, Slot> slots_;
    std::list<std::string> recent_;  // loaded ids, most recently used first
    std::uint64_t loadedBytes_ = 0;
};

}  // namespace glserve
