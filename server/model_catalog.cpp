#include "model_catalog.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "log.h"
#include "store/bake_cache.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

bool isModelFile(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".gltf" || ext == ".glb" || ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".3ds";
}

// The length of the UTF-8 sequence at s[i] if it is a valid one (shortest
// form, no surrogate, at most U+10FFFF), else 0.
std::size_t utf8Sequence(std::string_view s, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    if (c < 0x80) return 1;
    const std::size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k)
        if ((byte(i + k) & 0xc0) != 0x80) return 0;
    if ((c == 0xe0 && byte(i + 1) < 0xa0) || (c == 0xed && byte(i + 1) > 0x9f) || (c == 0xf0 && byte(i + 1) < 0x90) ||
        (c == 0xf4 && byte(i + 1) > 0x8f))
        return 0;
    return n;
}

nlohmann::json boundsJson(const Bounds& b) {
    return {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}};
}

}  // namespace

std::string printableName(std::string_view raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size();) {
        const std::size_t n = utf8Sequence(raw, i);
        const auto c = static_cast<unsigned char>(raw[i]);
        if (n == 0 || c < 0x20 || c == 0x7f) {
            char escaped[5];
            std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
            out += escaped;
            ++i;
        } else {
            out.append(raw, i, n);
            i += n;
        }
    }
    return out;
}

ModelCatalog::Loaded ModelCatalog::loadOne(const Pending& job, const BakeCache* cache) {
    Loaded out;
    try {
        if (cache) {
            BakeCache::Loaded loaded = cache->load(job.path, job.options);
            out.how = loaded.fromCache ? "read from its baked file in " + std::to_string(static_cast<long long>(loaded.milliseconds)) + " ms"
                                       : "baked into the cache (" + loaded.why + ")";
            out.fromCache = loaded.fromCache;
            out.model = std::move(loaded.model);
        } else {
            out.model = loadModel(job.path, job.options);
        }
    } catch (const ModelError& e) {
        out.error = e.what();
    }
    return out;
}

void ModelCatalog::refuse(const Pending& job, const std::string& reason) {
    // What GET /models says names the file by `shownPath` only: the server's own folders are not the client's to know.
    std::string shown = reason;
    for (std::size_t at = shown.find(job.path); !job.path.empty() && at != std::string::npos;
         at = shown.find(job.path, at + job.shownPath.size()))
        shown.replace(at, job.path.size(), job.shownPath);
    refused_.push_back({job.shownPath, printableName(shown)});
    logWarning("model refused: " + printableName(reason));
}

void ModelCatalog::admit(const Pending& job, Loaded loaded, std::uint64_t& gpuBytes) {
    if (!loaded.error.empty()) return refuse(job, loaded.error);
    auto entry = std::make_unique<CatalogEntry>(CatalogEntry{job.name, job.shownPath, std::move(*loaded.model)});
    const Model& m = entry->model;
    if (gpuBytes + m.gpuBytes() > job.options.limits.maxGpuBytes)
        return refuse(job, job.path + ": needs " + std::to_string(m.gpuBytes()) + " bytes of GPU memory; with the models before it " +
                               "that is over the limit of " + std::to_string(job.options.limits.maxGpuBytes) + " (--max-gpu-bytes)");
    gpuBytes += m.gpuBytes();
    const std::string& name = job.name;
    for (const auto& w : m.warnings) logWarning("model " + name + ": " + w);
    for (const auto& line : m.info) logInfo("model " + name + ": " + line);
    // A model read from its baked file took no time to build: say how it came instead.
    const std::string built =
        loaded.fromCache ? ""
                         : " built in " + std::to_string(static_cast<long long>(m.lodBuild.milliseconds)) + " ms (" +
                               std::to_string(m.lodBuild.normalMaps) + " normal maps baked in " +
                               std::to_string(static_cast<long long>(m.lodBuild.normalMapMilliseconds)) + " ms), BVH in " +
                               std::to_string(static_cast<long long>(m.surface.buildMilliseconds())) + " ms, edges in " +
                               std::to_string(static_cast<long long>(m.edgeBuild.milliseconds)) + " ms,";
    logInfo("model " + name + ": " + std::to_string(m.triangleCount()) + " triangles, " + std::to_string(m.primitives.size()) +
            " primitives, " + std::to_string(m.materials.size()) + " materials, " + std::to_string(m.textures.size()) +
            " textures, " + std::to_string(m.gpuBytes()) + " GPU bytes, " + std::to_string(m.lodBuild.levels) + " LOD levels in " +
            std::to_string(m.lodBuild.primitivesWithLevels) + " primitives (" + std::to_string(m.lodBuild.normalMaps) + " normal maps, " +
            std::to_string(m.lodBuild.normalMapTexels) + " texels), collision BVH of " + std::to_string(m.surface.nodeCount()) +
            " nodes, " + std::to_string(m.edgeBuild.edges) + " feature edges (gpaa);" + built + " from " + job.path +
            (loaded.how.empty() ? "" : "; " + loaded.how));
    entries_.push_back(std::move(entry));
}

ModelCatalog ModelCatalog::load(Model house, const std::string& housePath, const std::vector<std::string>& paths,
                                const ModelLoadOptions& options, const BakeCache* cache) {
    ModelCatalog catalog;
    std::uint64_t gpuBytes = house.gpuBytes();
    std::vector<Pending> pending;
    catalog.entries_.push_back(std::make_unique<CatalogEntry>(CatalogEntry{"house", housePath, std::move(house)}));
    for (const std::string& root : paths) {
        std::error_code ec;
        if (fs::is_directory(root, ec)) {
            std::vector<fs::path> files;
            // Directory symlinks are not followed: a folder's models are below it.
            for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
                 !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
                if (it->is_regular_file(ec) && isModelFile(it->path())) files.push_back(it->path());
            const std::string folder = printableName(fs::path(root).lexically_normal().filename().string().empty()
                                                         ? fs::path(root).lexically_normal().parent_path().filename().string()
                                                         : fs::path(root).lexically_normal().filename().string());
            if (ec) catalog.refused_.push_back({folder, folder + ": cannot list the folder: " + ec.message()});
            std::sort(files.begin(), files.end());
            // A model below the folder may name files anywhere below it (../textures/x.png), never outside.
            ModelLoadOptions within = options;
            within.root = root;
            for (const fs::path& file : files) {
                const fs::path relative = fs::relative(file, root);
                // Named by its path below the folder, made printable (a Latin-1 "caf\xE9.obj" is "caf\\xE9").
                const std::string name = printableName(fs::path(relative).replace_extension().generic_string());
                catalog.queue(pending, name, file.string(), printableName(relative.generic_string()), within);
            }
        } else {
            catalog.queue(pending, printableName(fs::path(root).stem().string()), root, printableName(fs::path(root).filename().string()),
                          options);
        }
    }
    // Loaded (or read from the cache) two at a time, then admitted in their order, so
    // that the budget and the names go as they would one by one.
    std::vector<std::optional<Loaded>> loaded(pending.size());
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < pending.size();) loaded[i] = loadOne(pending[i], cache);
    };
    {
        std::vector<std::jthread> threads;
        const unsigned helpers = std::min<unsigned>(pending.size() > 1 ? 1 : 0, std::max(1u, std::thread::hardware_concurrency()) - 1);
        for (unsigned t = 0; t < helpers; ++t) threads.emplace_back(work);
        work();
    }
    for (std::size_t i = 0; i < pending.size(); ++i) catalog.admit(pending[i], std::move(*loaded[i]), gpuBytes);
    return catalog;
}

void ModelCatalog::queue(std::vector<Pending>& pending, const std::string& name, const std::string& path,
                         const std::string& shownPath, const ModelLoadOptions& options) {
    Pending job{name, path, shownPath, options};
    const bool taken = name == "house" || std::any_of(pending.begin(), pending.end(), [&](const Pending& p) { return p.name == name; });
    if (taken) return refuse(job, path + ": the name \"" + name + "\" is taken; rename the file");
    pending.push_back(std::move(job));
}

nlohmann::json modelEntryJson(const std::string& name, const Model& m) {
    return {{"name", name},
            {"triangles", m.triangleCount()},
            {"primitives", m.primitives.size()},
            {"materials", m.materials.size()},
            {"textures", m.textures.size()},
            {"bounds", boundsJson(m.bounds)},
            {"gpu_bytes", m.gpuBytes()}};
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

std::string ModelCatalog::toJson() const {
    // A name or a reason may hold a file name's invalid UTF-8: replaced, never thrown over.
    return listing().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json ModelCatalog::listing() const {
    using nlohmann::json;
    json models = json::array();
    for (const auto& e : entries_) {
        json entry = modelEntryJson(e->name, e->model);
        if (models.empty()) entry["default"] = true;  // the house: what a request without "model" draws
        models.push_back(std::move(entry));
    }
    json refused = json::array();
    for (const auto& r : refused_) refused.push_back({{"path", r.path}, {"reason", r.reason}});
    return json{{"models", models}, {"refused", refused}};
}

}  // namespace glserve
