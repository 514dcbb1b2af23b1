#include "model_catalog.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "log.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

bool isModelFile(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".gltf" || ext == ".glb" || ext == ".obj";
}

nlohmann::json boundsJson(const Bounds& b) {
    return {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}};
}

}  // namespace

void ModelCatalog::add(const std::string& name, const std::string& path, const ModelLoadOptions& options,
                       std::uint64_t& gpuBytes) {
    auto refuse = [&](const std::string& reason) {
        refused_.push_back({path, reason});
        logWarning("model refused: " + reason);
    };
    if (name == "house" || find(name)) return refuse(path + ": the name \"" + name + "\" is taken; rename the file");
    try {
        auto entry = std::make_unique<CatalogEntry>(CatalogEntry{name, path, loadModel(path, options)});
        const Model& m = entry->model;
        if (gpuBytes + m.gpuBytes() > options.limits.maxGpuBytes)
            return refuse(path + ": needs " + std::to_string(m.gpuBytes()) + " bytes of GPU memory; with the models before it " +
                          "that is over the limit of " + std::to_string(options.limits.maxGpuBytes) + " (--max-gpu-bytes)");
        gpuBytes += m.gpuBytes();
        for (const auto& w : m.warnings) logWarning("model " + name + ": " + w);
        logInfo("model " + name + ": " + std::to_string(m.triangleCount()) + " triangles, " +
                std::to_string(m.primitives.size()) + " primitives, " + std::to_string(m.materials.size()) + " materials, " +
                std::to_string(m.textures.size()) + " textures, " + std::to_string(m.gpuBytes()) + " GPU bytes, " +
                std::to_string(m.lodBuild.levels) + " LOD levels in " + std::to_string(m.lodBuild.primitivesWithLevels) +
                " primitives built in " + std::to_string(static_cast<long long>(m.lodBuild.milliseconds)) + " ms (" +
                std::to_string(m.lodBuild.normalMaps) + " normal maps, " + std::to_string(m.lodBuild.normalMapTexels) +
                " texels, baked in " + std::to_string(static_cast<long long>(m.lodBuild.normalMapMilliseconds)) +
                " ms), collision BVH of " +
                std::to_string(m.surface.nodeCount()) + " nodes in " + std::to_string(static_cast<long long>(m.surface.buildMilliseconds())) +
                " ms, " + std::to_string(m.edgeBuild.edges) + " feature edges (gpaa) in " +
                std::to_string(static_cast<long long>(m.edgeBuild.milliseconds)) + " ms, from " + path);
        entries_.push_back(std::move(entry));
    } catch (const ModelError& e) {
        refuse(e.what());
    }
}

ModelCatalog ModelCatalog::load(const std::vector<std::string>& paths, const ModelLoadOptions& options) {
    ModelCatalog catalog;
    std::uint64_t gpuBytes = 0;
    for (const std::string& root : paths) {
        std::error_code ec;
        if (fs::is_directory(root, ec)) {
            std::vector<fs::path> files;
            // Directory symlinks are not followed: a folder's models are below it.
            for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
                 !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
                if (it->is_regular_file(ec) && isModelFile(it->path())) files.push_back(it->path());
            if (ec) catalog.refused_.push_back({root, root + ": cannot list the folder: " + ec.message()});
            std::sort(files.begin(), files.end());
            for (const fs::path& file : files) {
                const std::string name = fs::relative(file, root).replace_extension().generic_string();
                catalog.add(name, file.string(), options, gpuBytes);
            }
        } else {
            catalog.add(fs::path(root).stem().string(), root, options, gpuBytes);
        }
    }
    return catalog;
}

std::optional<int> ModelCatalog::find(std::string_view name) const {
    for (std::size_t i = 0; i < entries_.size(); ++i)
        if (entries_[i]->name == name) return static_cast<int>(i);
    return std::nullopt;
}

std::vector<const Model*> ModelCatalog::models() const {
    std::vector<const Model*> out;
    for (const auto& e : entries_) out.push_back(&e->model);
    return out;
}

std::string ModelCatalog::toJson(const Mesh& house) const {
    using nlohmann::json;
    json models = json::array();
    models.push_back({{"name", "house"},
                      {"default", true},
                      {"triangles", house.indices.size() / 3},
                      {"primitives", 1},
                      {"materials", 1},
                      {"textures", 0},
                      {"bounds", boundsJson(house.bounds)},
                      {"gpu_bytes", house.vertices.size() * 32 + house.indices.size() * 2}});
    for (const auto& e : entries_) {
        const Model& m = e->model;
        models.push_back({{"name", e->name},
                          {"triangles", m.triangleCount()},
                          {"primitives", m.primitives.size()},
                          {"materials", m.materials.size()},
                          {"textures", m.textures.size()},
                          {"bounds", boundsJson(m.bounds)},
                          {"gpu_bytes", m.gpuBytes()}});
    }
    json refused = json::array();
    for (const auto& r : refused_) refused.push_back({{"path", r.path}, {"reason", r.reason}});
    return json{{"models", models}, {"refused", refused}}.dump();
}

}  // namespace glserve
