#include "model_registry.h"

#include <filesystem>

#include "log.h"
#include "store/baked_file.h"
#include "store/sha256.h"

namespace glserve {

ModelRegistry::ModelRegistry(const ModelCatalog& catalog, const ModelStore* store, std::string identity, std::uint64_t budgetBytes)
    : catalog_(catalog), store_(store), identity_(std::move(identity)), budget_(budgetBytes) {
    // The catalog owns its models and outlives every request and worker; these
    // own nothing, but workers may hold weak references to them as to uploads.
    for (const auto& entry : catalog_.entries())
        catalogModels_.push_back(std::shared_ptr<const Model>(&entry->model, [](const Model*) {}));
}

std::shared_ptr<const Model> ModelRegistry::read(const std::string& id) const {
    const std::string path = store_->bakedPathOf(id);
    try {
        return std::make_shared<const Model>(readBakedFile(path, identity_, UINT64_MAX).model);
    } catch (const BakedFileError& e) {
        if (!rebake_) throw ModelError(e.what());
        logWarning(std::string("model ") + id + ": " + (e.stale ? "baked by another build" : "baked file damaged") + " (" +
                   e.what() + "); baking it again from its parts");
    }
    rebake_(id);
    try {
        return std::make_shared<const Model>(readBakedFile(path, identity_, UINT64_MAX).model);
    } catch (const BakedFileError& e) {
        throw ModelError(std::string("model ") + id + ": its baked file cannot be used even after baking it again: " + e.what());
    }
}

std::optional<ModelRegistry::Found> ModelRegistry::find(const std::string& nameOrId, Clock::time_point deadline) {
    if (const auto index = catalog_.find(nameOrId)) {
        Found found;
        found.index = 0;
        found.model = &catalog_.entries()[static_cast<std::size_t>(*index)]->model;
        // Every model but the house reaches a worker's GPU on its first frame there
        // (FrameSpec::stored), so that a start uploads nothing a request may never draw.
        if (*index != 0) found.stored = catalogModels_[static_cast<std::size_t>(*index)];
        return found;
    }
    if (!store_ || !isSha256Hex(nameOrId)) return std::nullopt;
    const std::string& id = nameOrId;
    std::error_code error;
    if (!std::filesystem::exists(store_->folderOf(id) + "/meta.json", error)) {
        forget(id);  // deleted, perhaps by another replica
        return std::nullopt;
    }
    Found found;
    found.id = id;
    std::unique_lock lock(mutex_);
    auto it = slots_.find(id);
    if (it != slots_.end() && it->second.model) {
        recent_.splice(recent_.begin(), recent_, it->second.recent);
        found.stored = it->second.model;
        found.model = found.stored.get();
        return found;
    }
    const auto start = Clock::now();
    if (it != slots_.end()) {
        auto pending = it->second.pending;
        lock.unlock();
        found.waitedForAnother = true;
        if (pending.wait_until(deadline) != std::future_status::ready)
            throw LoadTimeout("model " + id + " is still loading; its deadline passed first");
        found.stored = pending.get();  // rethrows the load's error
    } else {
        std::promise<std::shared_ptr<const Model>> promise;
        slots_[id].pending = promise.get_future().share();
        lock.unlock();
        try {
            auto model = read(id);
            {
                std::lock_guard relock(mutex_);
                insertLoaded(id, model);
            }
            promise.set_value(model);
            found.stored = std::move(model);
        } catch (...) {
            {
                std::lock_guard relock(mutex_);
                slots_.erase(id);
            }
            promise.set_exception(std::current_exception());
            throw;
        }
    }
    found.model = found.stored.get();
    found.loadMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return found;
}

void ModelRegistry::insertLoaded(const std::string& id, std::shared_ptr<const Model> model) {
    Slot& slot = slots_[id];
    if (slot.model) {
        loadedBytes_ -= slot.bytes;
        recent_.erase(slot.recent);
    }
    slot.pending = {};
    slot.bytes = model->gpuBytes();
    slot.model = std::move(model);
    recent_.push_front(id);
    slot.recent = recent_.begin();
    loadedBytes_ += slot.bytes;
    trim(id);
}

void ModelRegistry::adopt(const std::string& id, std::shared_ptr<const Model> model) {
    std::lock_guard lock(mutex_);
    const auto it = slots_.find(id);
    if (it != slots_.end() && !it->second.model) return;  // being read: that read will put it in place
    insertLoaded(id, std::move(model));
}

void ModelRegistry::trim(const std::string& keep) {
    while (loadedBytes_ > budget_ && !recent_.empty()) {
        const std::string victim = recent_.back();
        if (victim == keep) break;
        recent_.pop_back();
        const auto it = slots_.find(victim);
        loadedBytes_ -= it->second.bytes;
        slots_.erase(it);  // a request drawing it holds its own reference
    }
}

void ModelRegistry::forget(const std::string& id) {
    std::lock_guard lock(mutex_);
    const auto it = slots_.find(id);
    if (it == slots_.end() || !it->second.model) return;
    loadedBytes_ -= it->second.bytes;
    recent_.erase(it->second.recent);
    slots_.erase(it);
}

std::size_t ModelRegistry::loadedCount() const {
    std::lock_guard lock(mutex_);
    return recent_.size();
}

std::uint64_t ModelRegistry::loadedBytes() const {
    std::lock_guard lock(mutex_);
    return loadedBytes_;
}

}  // namespace glserve
