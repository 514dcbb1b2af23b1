// Reads a request body as it arrives, framed by Content-Length or chunked, never past its limits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "request_head.h"

namespace glserve {

// The longest chunk-size line (size and extensions), and the most trailer bytes.
constexpr std::size_t kMaxChunkLineBytes = 1024;
constexpr std::size_t kMaxTrailerBytes = 8 * 1024;

// A file a request body streams into (an upload), removed when its last
// holder lets go unless someone took it (release: renamed elsewhere).
class BodyFile {
public:
    // Creates `path` (O_EXCL); throws std::runtime_error if it cannot.
    explicit BodyFile(std::string path);
    ~BodyFile();
    BodyFile(const BodyFile&) = delete;
    BodyFile& operator=(const BodyFile&) = delete;

    int fd() const { return fd_; }
    const std::string& path() const { return path_; }
    // Closes it for writing; the file stays where it is until the holder lets go.
    void finish();
    // The file is someone else's now (moved away): nothing is removed.
    void release() { released_ = true; }
    // Removes it now (once its route is done with it), before the answer goes out.
    void discard();

private:
    std::string path_;
    int fd_ = -1;
    bool released_ = false;
};

// Decodes one body into memory. The decoded bytes are counted against
// `maxBody` as each chunk's size is read (413 before a byte of a chunk that
// would pass it is taken); chunk-size lines and trailers are counted against
// a framing budget of their own, so that a body of one-byte chunks or of
// endless extensions is refused too. Lines end in CRLF, as in a head.
class RequestBodyReader {
public:
    enum class State { NeedMore, Complete, Refused };

    // `sinkFd` >= 0: the decoded bytes are written there as they arrive (an
    // upload streaming to a file) instead of kept; what the reader holds is
    // then at most one chunk-size line, whatever the body's size.
    RequestBodyReader(BodyFraming framing, std::size_t maxBody, int sinkFd = -1);

    // Consumes bytes of `input` up to the end of the body; what follows (a pipelined request) stays in `input`.
    State feed(std::string_view& input);

    State state() const { return state_; }
    std::string takeBody() { return std::move(body_); }
    const WireRefusal& refusal() const { return refusal_; }

private:
    enum class Step { Data, SizeLine, DataEnd, Trailers };

    State refuse(int status, std::string error);
    State feedLength(std::string_view& input);
    State feedChunked(std::string_view& input);
    // Bytes of a line up to its CRLF; true once the line is whole (in line_).
    bool readLine(std::string_view& input, std::size_t limit, const char* what);
    State acceptSizeLine();
    State acceptTrailerLine();
    // Keeps `data` (in body_, or written to the sink); false once refused.
    bool keep(std::string_view data);

    BodyFraming framing_;
    std::size_t maxBody_, framingBudget_, framingUsed_ = 0;  // the budget: size lines, their CRLFs and trailers together
    State state_ = State::NeedMore;
    Step step_;
    std::uint64_t chunkLeft_ = 0;  // data bytes of the current chunk (or the Content-Length) still to come
    std::string line_;
    bool sawCR_ = false;
    std::size_t trailerBytes_ = 0;
    std::string body_;
    int sinkFd_ = -1;
    std::uint64_t received_ = 0;  // decoded bytes so far, kept or written
    WireRefusal refusal_;
};

}  // namespace glserve
