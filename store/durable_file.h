// Files written so that a crash at any moment leaves the old state or the new one, never a part: a temporary name, fsync, rename, fsync of the folder.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace glserve {

// The file system refused (no space, no permission, an I/O error); the message names the path and errno's reason.
struct StoreError : std::runtime_error {
    StoreError(const std::string& message, int error) : std::runtime_error(message), errorNumber(error) {}
    int errorNumber = 0;  // errno (ENOSPC: the disk is full)
};

// Flushes a file's or a folder's bytes and metadata to the disk.
void fsyncPath(const std::string& path);

// Writes `bytes` under a temporary name beside `path`, fsyncs it, renames it
// onto `path` and fsyncs the folder.
void writeFileDurably(const std::string& path, std::span<const std::uint8_t> bytes);

// Renames `from` onto `to` and fsyncs the folder `to` lies in. A folder
// `to` that exists and is not empty is left as it is: false (someone else
// stored it first). Throws StoreError for any other failure.
bool renameDurably(const std::string& from, const std::string& to);

// A regular file's bytes, at most maxBytes (StoreError past it).
std::vector<std::uint8_t> readWholeFile(const std::string& path, std::uint64_t maxBytes);

// A regular file mapped read-only (private) with its pages populated up
// front, at most maxBytes; StoreError otherwise. Unmapped when it goes.
class MappedFile {
public:
    MappedFile(const std::string& path, std::uint64_t maxBytes);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

private:
    const std::uint8_t* data_ = nullptr;
    std::size_t size_ = 0;
};

// Creates the folder and those above it; throws StoreError if it cannot.
void makeFolders(const std::string& path);

// Removes a file or a folder with everything below it; what does not exist is fine.
void removeTree(const std::string& path);

// The size of every regular file below `path`, together.
std::uint64_t treeBytes(const std::string& path);

// A name no other process or thread picks: the process id, a counter and random bits.
std::string uniqueName(const std::string& prefix);

}  // namespace glserve
