// The only way a loader reaches the file system: names resolved inside the model's folder, with a size cap.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "model.h"

namespace glserve {

// A file a model names that is not there (a name that is refused, or there and unreadable, is a ModelError).
struct MissingFileError : ModelError {
    using ModelError::ModelError;
};

// A model's folder. Every file a model names (glTF buffers and images, OBJ
// mtllib and map_Kd) is read through here, so that a hostile file cannot make
// the server read /etc/passwd, a sibling folder or a device.
class ModelFolder {
public:
    // `folder` empty: every read is refused (a model parsed from memory).
    // `root`: the folder names may reach (the --models folder the model was
    // found in), which holds `folder`; empty, or not holding it: `folder` itself.
    // `observer` (may be null or empty) is told of every read (ModelLoadOptions::fileRead).
    explicit ModelFolder(std::string folder, std::string root = {}, const FileReadObserver* observer = nullptr);

    // Reads `name` (relative to the folder, '/'-separated). Refused with a
    // ModelError naming `what` and the reason: an empty, absolute or
    // drive-letter name, a URL, an empty component, a NUL byte, a `..` where
    // the root is the folder itself, a target outside the root once `..` and
    // symlinks are resolved, anything but a regular file, a file over
    // maxBytes. A name that is simply not there is a MissingFileError.
    std::vector<std::uint8_t> read(std::string_view name, std::uint64_t maxBytes, std::string_view what) const;

    const std::string& path() const { return folder_; }

private:
    std::string folder_;  // as given, for messages
    std::string real_;    // realpath of the folder, "" when it has none
    std::string root_;    // realpath of the root: real_, or a folder above it
    const FileReadObserver* observer_;
};

// Reads `name` from `folder` as one of the files a model names, which may
// hold `maxBytes` all together: `readSoFar` counts what the others took (a
// thousand references to one file would read it a thousand times).
std::vector<std::uint8_t> readWithin(const ModelFolder& folder, std::string_view name, std::uint64_t maxBytes,
                                     std::uint64_t& readSoFar, std::string_view what);

// Reads a whole regular file of at most maxBytes; ModelError otherwise.
std::vector<std::uint8_t> readModelFile(const std::string& path, std::uint64_t maxBytes);

}  // namespace glserve
