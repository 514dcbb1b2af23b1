// multipart/form-data read from a file in bounded pieces: each file part written to a folder of its own name, never held whole.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace glserve {

// A body that is not the multipart it says it is, or a part name that is refused; the message says which part and why.
struct MultipartError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

struct UploadPart {
    std::string name;  // its filename, '/'-separated and checked by uploadPartNameError
    std::uint64_t bytes = 0;
};

struct MultipartContents {
    std::vector<UploadPart> files;  // in the body's order
    std::string label;              // the "name" field, if any
};

// The boundary of a "multipart/form-data; boundary=..." Content-Type, or nullopt when the type is another.
// Throws MultipartError when it is multipart/form-data without a usable boundary.
std::optional<std::string> multipartBoundary(std::string_view contentType);

// Why `name` cannot be a part's name (empty: it can): a relative path of
// plain components, no ".", "..", empty component, backslash, drive letter,
// control byte, at most 255 bytes. Parts are files below one folder, and what
// a model names must be one of them.
std::string uploadPartNameError(std::string_view name);

// Reads `bodyPath`, writing every part that has a filename to
// `folder`/filename (folders made as the names need); a field named "name"
// without a filename is the label; any other field, a repeated filename or
// more than maxParts parts is refused. Holds at most about 1 MiB at a time.
MultipartContents splitMultipart(const std::string& bodyPath, const std::string& boundary, const std::string& folder,
                                 std::size_t maxParts = 1000);

}  // namespace glserve
