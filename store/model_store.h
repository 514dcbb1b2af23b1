// Uploaded models on disk, by id: each a folder of its parts, its baked file and its metadata, that appears whole (renamed into place) or not at all.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace glserve {

// One stored model as the store knows it: what GET /models lists without loading it.
struct StoredModel {
    std::string id;        // SHA-256 of the upload's canonical form (64 hex digits)
    std::string metadata;  // meta.json's text, written by whoever stored it
    std::uint64_t bytes = 0;  // on disk: its parts, baked file and metadata
};

// ROOT/models/<id>/{parts/..., model.bake, meta.json} and ROOT/tmp/, where
// uploads stream and stage. Several processes (replicas) may share ROOT: a
// model is stored by one rename, the first wins, and the others find it.
class ModelStore {
public:
    // Creates ROOT and its folders if missing; throws StoreError if it cannot.
    ModelStore(std::string root, std::uint64_t maxBytes);

    // Removes what interrupted uploads and deletes left in tmp/: entries of
    // this host whose process is gone, and any older than a day (another
    // host's, or an untagged one). Returns the names removed, for the log.
    std::vector<std::string> sweep() const;

    // A fresh name in tmp/ (not created), tagged so that sweep() knows whose it is.
    std::string temporaryPath(const std::string& what) const;

    std::vector<StoredModel> list() const;  // by id
    std::optional<StoredModel> find(const std::string& id) const;
    std::string folderOf(const std::string& id) const { return root_ + "/models/" + id; }
    std::string bakedPathOf(const std::string& id) const { return folderOf(id) + "/model.bake"; }
    std::string partsOf(const std::string& id) const { return folderOf(id) + "/parts"; }

    // fsyncs every file and folder below `staged` (parts/, model.bake,
    // meta.json), then renames it to models/<id> and fsyncs models/. False:
    // another upload stored it first (`staged` is removed).
    bool commit(const std::string& staged, const std::string& id) const;

    // Renames models/<id> into tmp/ (it is gone at once, for every replica), then removes it. False: no such model.
    bool remove(const std::string& id) const;

    // Bytes below models/; and the most it may hold (--max-store-bytes).
    std::uint64_t usedBytes() const;
    std::uint64_t maxBytes() const { return maxBytes_; }
    const std::string& root() const { return root_; }

private:
    std::string root_;
    std::uint64_t maxBytes_;
};

// fsyncs every regular file and folder below `path`, deepest first, and `path` itself.
void fsyncTree(const std::string& path);

}  // namespace glserve
