// The only way a loader reaches the file system: names resolved inside the model's folder, with a size cap.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace glserve {

// A model's folder. Every file a model names (glTF buffers and images, OBJ
// mtllib and map_Kd) is read through here, so that a hostile file cannot make
// the server read /etc/passwd, a sibling folder or a device.
class ModelFolder {
public:
    // `folder` empty: every read is refused (a model parsed from memory).
    explicit ModelFolder(std::string folder);

    // Reads `name` (relative, '/'-separated) from the folder. Refused with a
    // ModelError naming `what` and the reason: an empty, absolute or
    // drive-letter name, a `..` or empty component, a NUL byte, a target
    // outside the folder once symlinks are resolved, anything but a regular
    // file, a file over maxBytes.
    std::vector<std::uint8_t> read(std::string_view name, std::uint64_t maxBytes, std::string_view what) const;

    const std::string& path() const { return folder_; }

private:
    std::string folder_;  // as given, for messages
    std::string real_;    // realpath of the folder, "" when it has none
};

// Reads `name` from `folder` as one of the files a model names, which may
// hold `maxBytes` all together: `readSoFar` counts what the others took (a
// thousand references to one file would read it a thousand times).
std::vector<std::uint8_t> readWithin(const ModelFolder& folder, std::string_view name, std::uint64_t maxBytes,
                                     std::uint64_t& readSoFar, std::string_view what);

// Reads a whole regular file of at most maxBytes; ModelError otherwise.
std::vector<std::uint8_t> readModelFile(const std::string& path, std::uint64_t maxBytes);

}  // namespace glserve
