#include "multipart_body.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include "store/durable_file.h"

namespace glserve {
namespace {

constexpr std::size_t kReadBlock = 1u << 20;
constexpr std::size_t kMaxPartHeaderBytes = 16 * 1024;
constexpr std::size_t kMaxLabelBytes = 256;
constexpr std::size_t kMaxPaddingBytes = 1024;  // spaces and tabs after a boundary

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

// A parameter of a header value (`key=value` or `key="value"`, after the first ';'), or nullopt.
std::optional<std::string> parameter(std::string_view value, std::string_view key) {
    std::size_t at = value.find(';');
    while (at != std::string_view::npos) {
        std::string_view rest = trim(value.substr(at + 1));
        const auto eq = rest.find('=');
        const auto nextSemicolon = rest.find(';');
        if (eq != std::string_view::npos && (nextSemicolon == std::string_view::npos || eq < nextSemicolon) &&
            lower(trim(rest.substr(0, eq))) == key) {
            std::string_view v = trim(rest.substr(eq + 1));
            if (!v.empty() && v.front() == '"') {
                std::string out;
                for (std::size_t i = 1; i < v.size(); ++i) {
                    if (v[i] == '\\' && i + 1 < v.size()) out += v[++i];
                    else if (v[i] == '"') return out;
                    else out += v[i];
                }
                return std::nullopt;  // no closing quote
            }
            const auto end = v.find(';');
            return std::string(trim(v.substr(0, end)));
        }
        const std::size_t next = value.find(';', at + 1);
        at = next;
    }
    return std::nullopt;
}

class BodyReader {
public:
    explicit BodyReader(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        if (fd_ < 0) throw StoreError("cannot open the upload " + path + ": " + std::strerror(errno), errno);
    }
    ~BodyReader() { ::close(fd_); }
    // Appends up to a block to `buffer`; false at the end of the body.
    bool fill(std::string& buffer) {
        const std::size_t before = buffer.size();
        buffer.resize(before + kReadBlock);
        ssize_t n;
        do n = ::read(fd_, buffer.data() + before, kReadBlock);
        while (n < 0 && errno == EINTR);
        if (n < 0) throw StoreError(std::string("cannot read the upload: ") + std::strerror(errno), errno);
        buffer.resize(before + static_cast<std::size_t>(n));
        return n > 0;
    }

private:
    int fd_;
};

class PartFile {
public:
    PartFile(const std::string& path) {
        makeFolders(std::filesystem::path(path).parent_path().string());
        fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd_ < 0) throw StoreError("cannot create " + path + ": " + std::strerror(errno), errno);
    }
    ~PartFile() { ::close(fd_); }
    void write(std::string_view data) {
        while (!data.empty()) {
            const ssize_t n = ::write(fd_, data.data(), data.size());
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) throw StoreError(std::string("cannot write a part: ") + std::strerror(n < 0 ? errno : EIO), n < 0 ? errno : EIO);
            data.remove_prefix(static_cast<std::size_t>(n));
        }
    }

private:
    int fd_ = -1;
};

struct PartHead {
    std::string field, filename;
    bool hasFilename = false;
};

PartHead parsePartHead(std::string_view head, std::size_t index) {
    PartHead part;
    bool disposition = false;
    std::size_t at = 0;
    while (at < head.size()) {
        std::size_t end = head.find("\r\n", at);
        if (end == std::string_view::npos) end = head.size();
        const std::string_view line = head.substr(at, end - at);
        at = end + 2;
        const auto colon = line.find(':');
        if (colon == std::string_view::npos) throw MultipartError("part " + std::to_string(index + 1) + ": a header line without a colon");
        if (lower(trim(line.substr(0, colon))) != "content-disposition") continue;
        const std::string_view value = trim(line.substr(colon + 1));
        if (lower(value.substr(0, value.find(';'))) != "form-data")
            throw MultipartError("part " + std::to_string(index + 1) + ": Content-Disposition is not form-data");
        disposition = true;
        part.field = parameter(value, "name").value_or("");
        if (auto filename = parameter(value, "filename")) {
            part.filename = std::move(*filename);
            part.hasFilename = true;
        }
    }
    if (!disposition) throw MultipartError("part " + std::to_string(index + 1) + " has no Content-Disposition");
    return part;
}

}  // namespace

std::optional<std::string> multipartBoundary(std::string_view contentType) {
    if (lower(trim(contentType.substr(0, contentType.find(';')))) != "multipart/form-data") return std::nullopt;
    const auto boundary = parameter(contentType, "boundary");
    if (!boundary || boundary->empty() || boundary->size() > 70)
        throw MultipartError("multipart/form-data needs a boundary of 1 to 70 characters");
    return boundary;
}

std::string uploadPartNameError(std::string_view name) {
    if (name.empty()) return "it is empty";
    if (name.size() > 255) return "it is longer than 255 bytes";
    if (name.front() == '/') return "it is an absolute path";
    if (name.size() >= 2 && name[1] == ':') return "it starts with a drive letter";
    for (unsigned char c : name)
        if (c < 0x20 || c == 0x7f) return "it holds a control character";
    if (name.find('\\') != std::string_view::npos) return "it holds a backslash (separate folders with /)";
    std::size_t at = 0;
    while (at <= name.size()) {
        const std::size_t end = std::min(name.find('/', at), name.size());
        const std::string_view component = name.substr(at, end - at);
        if (component.empty()) return "it has an empty path component";
        if (component == "." || component == "..") return "it has a . or .. component";
        at = end + 1;
    }
    return {};
}

MultipartContents splitMultipart(const std::string& bodyPath, const std::string& boundary, const std::string& folder,
                                 std::size_t maxParts) {
    BodyReader reader(bodyPath);
    const std::string delimiter = "\r\n--" + boundary;
    // As if the body began with a CRLF, so that its first delimiter looks like every other.
    std::string buffer = "\r\n";
    bool more = true;
    const auto need = [&](std::size_t bytes) {
        while (buffer.size() < bytes && more) more = reader.fill(buffer);
        return buffer.size() >= bytes;
    };
    // The preamble, up to the first delimiter.
    for (;;) {
        const auto at = buffer.find(delimiter);
        if (at != std::string::npos) {
            buffer.erase(0, at + delimiter.size());
            break;
        }
        if (!more) throw MultipartError("the body holds no part: its boundary never appears");
        if (buffer.size() > delimiter.size()) buffer.erase(0, buffer.size() - delimiter.size());
        more = reader.fill(buffer);
    }
    MultipartContents contents;
    std::set<std::string> names;
    for (std::size_t index = 0;; ++index) {
        if (!need(2)) throw MultipartError("the body ends after a boundary without its closing --");
        if (buffer.compare(0, 2, "--") == 0) break;  // the closing delimiter; the epilogue is ignored
        // Transport padding (spaces, tabs) may follow a boundary before its CRLF.
        std::size_t skip = 0;
        while (skip < kMaxPaddingBytes && need(skip + 1) && (buffer[skip] == ' ' || buffer[skip] == '\t')) ++skip;
        if (!need(skip + 2) || buffer.compare(skip, 2, "\r\n") != 0) throw MultipartError("a boundary is not followed by CRLF");
        buffer.erase(0, skip + 2);
        if (index >= maxParts) throw MultipartError("more than " + std::to_string(maxParts) + " parts");
        std::size_t headEnd;
        while ((headEnd = buffer.find("\r\n\r\n")) == std::string::npos) {
            if (buffer.size() > kMaxPartHeaderBytes || !more)
                throw MultipartError("part " + std::to_string(index + 1) + ": its headers do not end within " +
                                     std::to_string(kMaxPartHeaderBytes / 1024) + " KiB");
            more = reader.fill(buffer);
        }
        if (headEnd > kMaxPartHeaderBytes)
            throw MultipartError("part " + std::to_string(index + 1) + ": headers over " + std::to_string(kMaxPartHeaderBytes / 1024) + " KiB");
        const PartHead head = parsePartHead(std::string_view(buffer).substr(0, headEnd), index);
        buffer.erase(0, headEnd + 4);
        std::optional<PartFile> file;
        std::string label;
        if (head.hasFilename) {
            if (const std::string why = uploadPartNameError(head.filename); !why.empty())
                throw MultipartError("part \"" + head.filename + "\" is refused as a file name: " + why);
            if (!names.insert(head.filename).second) throw MultipartError("two parts are named \"" + head.filename + "\"");
            // "a" and "a/b.png" cannot both be: one would be a file and a folder.
            for (const std::string& other : names)
                if (other != head.filename && (other.rfind(head.filename + "/", 0) == 0 || head.filename.rfind(other + "/", 0) == 0))
                    throw MultipartError("parts \"" + other + "\" and \"" + head.filename + "\" make one name both a file and a folder");
            file.emplace(folder + "/" + head.filename);
            contents.files.push_back({head.filename, 0});
        } else if (head.field != "name") {
            throw MultipartError("field \"" + head.field + "\" is not one this route takes (files, and \"name\": the model's label)");
        }
        // The part's data, up to the next delimiter, written as it comes.
        for (;;) {
            const auto at = buffer.find(delimiter);
            const std::size_t take = at != std::string::npos ? at : buffer.size() > delimiter.size() ? buffer.size() - delimiter.size() : 0;
            const std::string_view data(buffer.data(), take);
            if (file) {
                file->write(data);
                contents.files.back().bytes += take;
            } else {
                label.append(data);
                if (label.size() > kMaxLabelBytes) throw MultipartError("the name field is longer than 256 bytes");
            }
            buffer.erase(0, at != std::string::npos ? at + delimiter.size() : take);
            if (at != std::string::npos) break;
            if (!more) throw MultipartError("the body ends inside part " + std::to_string(index + 1) + " (no closing boundary)");
            more = reader.fill(buffer);
        }
        if (!head.hasFilename) contents.label = label;
    }
    return contents;
}

}  // namespace glserve
