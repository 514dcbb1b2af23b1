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

// Decodes one body into memory. The decoded bytes are counted against
// `maxBody` as each chunk's size is read (413 before a byte of a chunk that
// would pass it is taken); chunk-size lines and trailers are counted against
// a framing budget of their own, so that a body of one-byte chunks or of
// endless extensions is refused too. Lines end in CRLF, as in a head.
class RequestBodyReader {
public:
    enum class State { NeedMore, Complete, Refused };

    RequestBodyReader(BodyFraming framing, std::size_t maxBody);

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

    BodyFraming framing_;
    std::size_t maxBody_, framingBudget_, framingUsed_ = 0;  // the budget: size lines, their CRLFs and trailers together
    State state_ = State::NeedMore;
    Step step_;
    std::uint64_t chunkLeft_ = 0;  // data bytes of the current chunk (or the Content-Length) still to come
    std::string line_;
    bool sawCR_ = false;
    std::size_t trailerBytes_ = 0;
    std::string body_;
    WireRefusal refusal_;
};

}  // namespace glserve
