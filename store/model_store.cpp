#include "model_store.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "durable_file.h"
#include "sha256.h"

namespace fs = std::filesystem;

namespace glserve {
namespace {

std::string hostName() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return "host";
    std::string host(name);
    std::replace(host.begin(), host.end(), '.', '_');  // '.' separates the tag's fields
    return host;
}

// "<host>.<pid>.<what>.<unique>": whose an entry of tmp/ is.
struct Tag {
    std::string host;
    long pid = 0;
};

std::optional<Tag> tagOf(const std::string& name) {
    const auto first = name.find('.');
    if (first == std::string::npos) return std::nullopt;
    const auto second = name.find('.', first + 1);
    if (second == std::string::npos) return std::nullopt;
    try {
        return Tag{name.substr(0, first), std::stol(name.substr(first + 1, second - first - 1))};
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

bool processAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

ModelStore::ModelStore(std::string root, std::uint64_t maxBytes) : root_(std::move(root)), maxBytes_(maxBytes) {
    makeFolders(root_ + "/models");
    makeFolders(root_ + "/tmp");
}

std::string ModelStore::temporaryPath(const std::string& what) const {
    return root_ + "/tmp/" + hostName() + "." + std::to_string(::getpid()) + "." + what + "." + uniqueName("");
}

std::vector<std::string> ModelStore::sweep() const {
    std::vector<std::string> swept;
    const std::string host = hostName();
    const auto now = fs::file_time_type::clock::now();
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(root_ + "/tmp", error)) {
        const std::string name = entry.path().filename().string();
        const auto tag = tagOf(name);
        std::error_code timeError;
        const auto age = now - fs::last_write_time(entry.path(), timeError);
        const bool old = !timeError && age > std::chrono::hours(24);
        // An untagged name is a file a child wrote beside its tagged target
        // (writeFileDurably's temporary): someone's, alive or not, until it is old.
        const bool orphan = tag && tag->host == host && (!processAlive(tag->pid) || tag->pid == ::getpid());
        if (!orphan && !old) continue;
        try {
            removeTree(entry.path().string());
            swept.push_back(name);
        } catch (const StoreError&) {
            // Left for the next start; the log line names what was swept, not this.
        }
    }
    std::sort(swept.begin(), swept.end());
    return swept;
}

std::vector<StoredModel> ModelStore::list() const {
    std::vector<StoredModel> models;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(root_ + "/models", error)) {
        const std::string id = entry.path().filename().string();
        if (!isSha256Hex(id)) continue;
        if (auto model = find(id)) models.push_back(std::move(*model));
    }
    std::sort(models.begin(), models.end(), [](const StoredModel& a, const StoredModel& b) { return a.id < b.id; });
    return models;
}

std::optional<StoredModel> ModelStore::find(const std::string& id) const {
    if (!isSha256Hex(id)) return std::nullopt;
    try {
        StoredModel model;
        model.id = id;
        const auto meta = readWholeFile(folderOf(id) + "/meta.json", 1 << 20);
        model.metadata.assign(meta.begin(), meta.end());
        model.bytes = treeBytes(folderOf(id));
        return model;
    } catch (const StoreError&) {
        return std::nullopt;  // not there (or being deleted: renamed away)
    }
}

void fsyncTree(const std::string& path) {
    std::error_code error;
    std::vector<std::string> folders;
    for (auto it = fs::recursive_directory_iterator(path, error); !error && it != fs::end(it); it.increment(error)) {
        if (it->is_directory()) folders.push_back(it->path().string());
        else if (it->is_regular_file()) fsyncPath(it->path().string());
    }
    if (error) throw StoreError("cannot walk " + path + ": " + error.message(), error.value());
    for (auto f = folders.rbegin(); f != folders.rend(); ++f) fsyncPath(*f);
    fsyncPath(path);
}

bool ModelStore::commit(const std::string& staged, const std::string& id) const {
    fsyncTree(staged);
    if (renameDurably(staged, folderOf(id))) return true;
    removeTree(staged);
    return false;
}

bool ModelStore::remove(const std::string& id) const {
    if (!isSha256Hex(id)) return false;
    const std::string doomed = temporaryPath("deleted");
    if (::rename(folderOf(id).c_str(), doomed.c_str()) != 0) {
        if (errno == ENOENT) return false;
        throw StoreError("cannot delete " + folderOf(id) + ": " + std::strerror(errno), errno);
    }
    fsyncPath(root_ + "/models");
    removeTree(doomed);
    return true;
}

std::uint64_t ModelStore::usedBytes() const { return treeBytes(root_ + "/models"); }

}  // namespace glserve
