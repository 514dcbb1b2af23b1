#include "durable_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace glserve {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int error) {
    throw StoreError(what + " " + path + ": " + std::strerror(error), error);
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

// A regular file of at most maxBytes, open for reading; its size in `size`.
int openRegular(const std::string& path, std::uint64_t maxBytes, std::size_t& size) {
    Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) fail("cannot open", path, errno);
    struct stat info {};
    if (::fstat(file.fd, &info) != 0) fail("cannot stat", path, errno);
    if (!S_ISREG(info.st_mode)) throw StoreError(path + " is not a regular file", EINVAL);
    if (static_cast<std::uint64_t>(info.st_size) > maxBytes)
        throw StoreError(path + " holds " + std::to_string(info.st_size) + " bytes, over the limit of " + std::to_string(maxBytes),
                         EFBIG);
    size = static_cast<std::size_t>(info.st_size);
    const int fd = file.fd;
    file.fd = -1;  // the caller's now
    return fd;
}

std::string parentOf(const std::string& path) {
    const std::string parent = std::filesystem::path(path).parent_path().string();
    return parent.empty() ? "." : parent;
}

}  // namespace

void fsyncPath(const std::string& path) {
    Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) fail("cannot open", path, errno);
    if (::fsync(file.fd) != 0) fail("cannot fsync", path, errno);
}

void writeFileDurably(const std::string& path, std::span<const std::uint8_t> bytes) {
    const std::string temporary = parentOf(path) + "/" + uniqueName(".tmp-");
    {
        Fd file{::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
        if (file.fd < 0) fail("cannot create", temporary, errno);
        std::size_t written = 0;
        while (written < bytes.size()) {
            const ssize_t n = ::write(file.fd, bytes.data() + written, bytes.size() - written);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int error = n < 0 ? errno : EIO;
                ::unlink(temporary.c_str());
                fail("cannot write", temporary, error);
            }
            written += static_cast<std::size_t>(n);
        }
        if (::fsync(file.fd) != 0) {
            const int error = errno;
            ::unlink(temporary.c_str());
            fail("cannot fsync", temporary, error);
        }
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary.c_str());
        fail("cannot rename into place", path, error);
    }
    fsyncPath(parentOf(path));
}

bool renameDurably(const std::string& from, const std::string& to) {
    if (::rename(from.c_str(), to.c_str()) != 0) {
        if (errno == ENOTEMPTY || errno == EEXIST) return false;
        fail("cannot rename " + from + " to", to, errno);
    }
    fsyncPath(parentOf(to));
    return true;
}

std::vector<std::uint8_t> readWholeFile(const std::string& path, std::uint64_t maxBytes) {
    std::size_t size = 0;
    Fd file{openRegular(path, maxBytes, size)};
    std::vector<std::uint8_t> bytes(size);
    std::size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t n = ::read(file.fd, bytes.data() + got, bytes.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("cannot read", path, errno);
        if (n == 0) break;  // shrank while read: what is there
        got += static_cast<std::size_t>(n);
    }
    bytes.resize(got);
    return bytes;
}

MappedFile::MappedFile(const std::string& path, std::uint64_t maxBytes) {
    Fd file{openRegular(path, maxBytes, size_)};
    if (size_ == 0) return;
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
    if (p == MAP_FAILED) fail("cannot map", path, errno);
    data_ = static_cast<const std::uint8_t*>(p);
}

MappedFile::~MappedFile() {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

void makeFolders(const std::string& path) {
    std::error_code error;
    std::filesystem::create_directories(path, error);
    if (error) throw StoreError("cannot create the folder " + path + ": " + error.message(), error.value());
}

void removeTree(const std::string& path) {
    std::error_code error;
    std::filesystem::remove_all(path, error);
    if (error) throw StoreError("cannot remove " + path + ": " + error.message(), error.value());
}

std::uint64_t treeBytes(const std::string& path) {
    std::uint64_t bytes = 0;
    std::error_code error;
    for (auto it = std::filesystem::recursive_directory_iterator(path, error); !error && it != std::filesystem::end(it);
         it.increment(error))
        if (it->is_regular_file(error)) bytes += it->file_size(error);
    return bytes;
}

std::string uniqueName(const std::string& prefix) {
    static std::atomic<unsigned long> counter{0};
    thread_local std::mt19937_64 random{std::random_device{}()};
    return prefix + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + "-" + std::to_string(random() % 1'000'000'007ull);
}

}  // namespace glserve
