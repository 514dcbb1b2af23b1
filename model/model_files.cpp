#include "model_files.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model.h"

namespace glserve {
namespace {

std::string realPath(const std::string& path) {
    std::unique_ptr<char, decltype(&std::free)> resolved(::realpath(path.c_str(), nullptr), &std::free);
    return resolved ? std::string(resolved.get()) : std::string();
}

// Why `name` may not be used as a path from a folder, or "" when it may; `..`
// only where `parentAllowed` (the resolved target is checked against the root).
std::string whyNotRelative(std::string_view name, bool parentAllowed) {
    if (name.empty()) return "the name is empty";
    if (name.find('\0') != std::string_view::npos) return "the name holds a NUL byte";
    if (name.front() == '/') return "it is an absolute path";
    if (name.size() >= 2 && name[1] == ':') return "it is a drive-letter path";
    if (name.find(':') != std::string_view::npos && name.find("://") != std::string_view::npos)
        return "it is a URL, not a file in the model's folder";
    std::size_t start = 0;
    while (start <= name.size()) {
        const std::size_t end = std::min(name.find('/', start), name.size());
        const std::string_view part = name.substr(start, end - start);
        if (part.empty()) return "it has an empty path component";
        if (part == ".." && !parentAllowed) return "it leaves the model's folder (\"..\")";
        start = end + 1;
    }
    return "";
}

std::vector<std::uint8_t> readOpen(int fd, const std::string& shown, std::uint64_t maxBytes) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw ModelError(shown + ": cannot stat: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) throw ModelError(shown + ": not a regular file");
    if (static_cast<std::uint64_t>(st.st_size) > maxBytes)
        throw ModelError(shown + ": " + std::to_string(st.st_size) + " bytes, over the limit of " +
                         std::to_string(maxBytes) + " bytes");
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw ModelError(shown + ": read failed: " + std::strerror(errno));
        if (n == 0) break;  // shrank while we read: take what is there
        done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
    return bytes;
}

struct Fd {
    int fd;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

ModelFolder::ModelFolder(std::string folder, std::string root, const FileReadObserver* observer)
    : folder_(std::move(folder)), observer_(observer && *observer ? observer : nullptr) {
    if (!folder_.empty()) real_ = realPath(folder_);
    root_ = real_;
    if (!real_.empty() && !root.empty()) {
        const std::string r = realPath(root);
        if (!r.empty() && (real_ == r || real_.compare(0, r.size() + 1, r + "/") == 0)) root_ = r;
    }
}

std::vector<std::uint8_t> ModelFolder::read(std::string_view name, std::uint64_t maxBytes, std::string_view what) const {
    const std::string shown = std::string(what) + " \"" + std::string(name) + "\"";
    if (const std::string why = whyNotRelative(name, root_ != real_); !why.empty()) throw ModelError(shown + " is refused: " + why);
    if (real_.empty()) throw ModelError(shown + " is refused: the model has no folder to read it from");
    const std::string joined = real_ + "/" + std::string(name);
    const std::string outside = shown + " is refused: it resolves outside the " +
                                std::string(root_ == real_ ? "model's folder" : "models folder");
    // First by the name alone, so that whether a file outside exists is never told.
    const std::string lexical = std::filesystem::path(joined).lexically_normal().string();
    if (lexical.compare(0, root_.size() + 1, root_ + "/") != 0) throw ModelError(outside);
    const std::string target = realPath(joined);
    if (target.empty()) {
        const int error = errno;
        if (error == ENOENT) {
            if (observer_) (*observer_)(lexical, nullptr);
            throw MissingFileError(shown + " cannot be read: " + std::strerror(error));
        }
        throw ModelError(shown + " cannot be read: " + std::strerror(error));
    }
    // Resolved, it must still lie below the root: a symlink or a `..` may point anywhere.
    if (target.compare(0, root_.size() + 1, root_ + "/") != 0) throw ModelError(outside);
    Fd file{::open(target.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK)};
    if (file.fd < 0) throw ModelError(shown + " cannot be opened: " + std::strerror(errno));
    auto bytes = readOpen(file.fd, shown, maxBytes);
    if (observer_) (*observer_)(target, &bytes);
    return bytes;
}

std::vector<std::uint8_t> readWithin(const ModelFolder& folder, std::string_view name, std::uint64_t maxBytes,
                                     std::uint64_t& readSoFar, std::string_view what) {
    const std::uint64_t left = maxBytes > readSoFar ? maxBytes - readSoFar : 0;
    const std::string together = " (the files a model names may hold " + std::to_string(maxBytes) +
                                 " bytes all together; " + std::to_string(readSoFar) + " are read)";
    if (left == 0) throw ModelError(std::string(what) + " \"" + std::string(name) + "\" is refused" + together);
    try {
        auto bytes = folder.read(name, left, what);
        readSoFar += bytes.size();
        return bytes;
    } catch (const MissingFileError&) {
        throw;  // not there: the budget has nothing to do with it
    } catch (const ModelError& e) {
        if (left < maxBytes) throw ModelError(e.what() + together);
        throw;
    }
}

std::vector<std::uint8_t> readModelFile(const std::string& path, std::uint64_t maxBytes) {
    // O_NONBLOCK: a FIFO named as a model must not hang start-up; fstat refuses it.
    Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
    if (file.fd < 0) throw ModelError(path + ": cannot open: " + std::strerror(errno));
    return readOpen(file.fd, path, maxBytes);
}

}  // namespace glserve
