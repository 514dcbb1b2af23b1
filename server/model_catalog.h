// The models a server offers, the house first: loaded and validated at start, each refused file said once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/model.h"

namespace glserve {

// A file name as a model's name: valid UTF-8 kept, every other byte and
// every control character written as \xNN, so that the name is printable,
// fits in JSON and still tells two files apart.
std::string printableName(std::string_view raw);

class BakeCache;

// A model's entry in GET /models: its name, triangles, primitives, materials, textures, bounds and GPU bytes.
nlohmann::json modelEntryJson(const std::string& name, const Model& model);

struct CatalogEntry {
    std::string name;  // what a request's "model" says
    std::string path;  // the file it came from, relative to its --models argument
    Model model;
};

struct RefusedModel {
    std::string path;    // relative to its --models argument, as CatalogEntry::path
    std::string reason;  // ModelError's line, naming the file by that path
};

class ModelCatalog {
public:
    ModelCatalog() = default;

    // The house first, as entry 0 named "house" (`housePath`: where it came
    // from, for GET /models), then each path: a file (named by its file name
    // without the extension), or a folder, every .gltf, .glb, .obj, .3ds, .stl and .ply below it
    // (named by the path relative to it without the extension; its files may
    // name others anywhere below the folder, never outside), in sorted
    // order. A file that fails is refused with its reason and skipped; so is
    // a name already taken ("house" always is) and a model past
    // limits.maxGpuBytes for all models together. Logs one line per model and per refusal.
    // With `cache`, each file is read from its baked file there when it has
    // one that still matches, else loaded and baked into it (store/bake_cache.h).
    static ModelCatalog load(Model house, const std::string& housePath, const std::vector<std::string>& paths,
                             const ModelLoadOptions& options, const BakeCache* cache = nullptr);

    const std::vector<std::unique_ptr<CatalogEntry>>& entries() const { return entries_; }
    const std::vector<RefusedModel>& refused() const { return refused_; }
    // The entry's index (FrameSpec::model), or nullopt; "house" is 0.
    std::optional<int> find(std::string_view name) const;
    // For Renderer: the models in index order (they live as long as the catalog).
    std::vector<const Model*> models() const;
    // GET /models: every model, the house first and marked the default (name,
    // triangles, primitives, materials, textures, bounds, GPU bytes), and
    // every refused file with its reason.
    std::string toJson() const;
    // The same as JSON: {"models": [...], "refused": [...]}.
    nlohmann::json listing() const;

private:
    struct Pending {  // a file to load, under the name it will have
        std::string name, path, shownPath;
        ModelLoadOptions options;
    };
    struct Loaded {
        std::optional<Model> model;
        std::string error;  // the loader's refusal, when no model
        std::string how;    // what the bake cache did, for the log
        bool fromCache = false;
    };
    void queue(std::vector<Pending>& pending, const std::string& name, const std::string& path, const std::string& shownPath,
               const ModelLoadOptions& options);
    static Loaded loadOne(const Pending& job, const BakeCache* cache);
    void admit(const Pending& job, Loaded loaded, std::uint64_t& gpuBytes);
    void refuse(const Pending& job, const std::string& reason);

    std::vector<std::unique_ptr<CatalogEntry>> entries_;  // stable addresses: renderers hold Model pointers
    std::vector<RefusedModel> refused_;
};

}  // namespace glserve
