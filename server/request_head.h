// The one reader of a request's head (RFC 9112): strict, incremental, with its limits counted as bytes arrive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace glserve {

// What to answer instead of serving the request; the connection closes after.
struct WireRefusal {
    WireRefusal() = default;
    WireRefusal(int s, std::string e, std::string h = {}) : status(s), error(std::move(e)), headers(std::move(h)) {}
    int status = 400;
    std::string error;  // one line, for the JSON body and the log
    std::string headers;  // extra header lines, each ending in CRLF (WWW-Authenticate on a 401)
};

// The largest request line plus headers; longer heads are answered 431.
constexpr std::size_t kMaxRequestHeadBytes = 32 * 1024;
// The longest request target (path and query); longer ones are answered 414.
constexpr std::size_t kMaxRequestTargetBytes = 8000;
// The longest header line (name, colon and value); longer ones are answered 431.
constexpr std::size_t kMaxFieldLineBytes = 8000;
// The most header fields a head may carry; more are answered 431.
constexpr std::size_t kMaxHeaderFields = 100;

// A head as read: every byte was accepted by one of the rules below.
struct RequestHead {
    std::string method, target, version;                        // version: "HTTP/1.1" or "HTTP/1.0"
    std::vector<std::pair<std::string, std::string>> fields;    // name as sent, value without surrounding whitespace
    std::size_t bytes = 0;                                      // on the wire, the blank line included

    // The values of every field named `name` (case-insensitive), in order.
    std::vector<std::string_view> values(std::string_view name) const;
};

// How the body that follows a head is framed.
struct BodyFraming {
    enum class Kind { None, Length, Chunked } kind = Kind::None;
    std::uint64_t length = 0;  // Kind::Length: the declared byte count
};

// Reads a head from bytes as they arrive. Lines end in CRLF; a bare LF, a
// bare CR, a control byte, an obs-fold continuation line, whitespace before
// a field's colon or a name that is not a token is refused (400) at the byte
// that breaks the rule, and so is a head past its size or field limits
// (414, 431), a method this server does not implement (501) and a version
// other than HTTP/1.0 and 1.1 (505): nothing past a refusal is read.
class RequestHeadParser {
public:
    enum class State { NeedMore, Complete, Refused };

    // Consumes bytes of `input` up to the end of the head (what follows it,
    // the body or a pipelined request, is left in `input`).
    State feed(std::string_view& input);

    State state() const { return state_; }
    bool started() const { return started_; }
    // After Complete: the head; after Refused: why.
    const RequestHead& head() const { return head_; }
    RequestHead takeHead() { return std::move(head_); }
    const WireRefusal& refusal() const { return refusal_; }

private:
    State refuse(int status, std::string error);
    // One complete line, without its CRLF.
    State acceptLine(std::string_view line);
    State acceptRequestLine(std::string_view line);
    State acceptField(std::string_view line);

    State state_ = State::NeedMore;
    bool started_ = false;      // a byte of the request line (not a leading empty line) arrived
    bool sawCR_ = false;        // the last byte consumed was a CR
    std::size_t leadingEmptyLines_ = 0;
    bool haveRequestLine_ = false;
    std::string line_;          // the line being read, without its CR
    RequestHead head_;
    WireRefusal refusal_;
};

// The framing of the body that follows `head` (RFC 9112 6): refuses
// Content-Length beside Transfer-Encoding, a Content-Length that is not one
// plain decimal (a sign, inner spaces, differing repeats), a transfer coding
// list whose last coding is not chunked (400) or that holds a coding this
// server does not decode (501), Transfer-Encoding in HTTP/1.0, an HTTP/1.1
// request without exactly one Host, and a declared length over `maxBody` (413).
std::variant<BodyFraming, WireRefusal> bodyFramingOf(const RequestHead& head, std::size_t maxBody);

// Whether the connection closes after this request's answer (Connection: close, or HTTP/1.0 without keep-alive).
bool closesAfter(const RequestHead& head);

// Whether the client waits for "100 Continue" before it sends the body.
bool expectsContinue(const RequestHead& head);

// Client bytes quoted in an error message: printable ASCII only, and short.
std::string quotedForError(std::string_view value);

// The reason phrase of a status the edge answers on its own.
const char* reasonPhrase(int status);

}  // namespace glserve
