// Checks a request head's framing (RFC 9112 length rules) before cpp-httplib parses it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace glserve {

// What to answer instead of serving the request; the connection closes after.
struct WireRefusal {
    int status = 400;
    std::string error;  // one line, for the JSON body and the log
};

// The largest request line plus headers; longer heads are answered 431.
constexpr std::size_t kMaxRequestHeadBytes = 32 * 1024;

// `head`: the request line and headers up to and including the blank line.
// Refuses what cpp-httplib would get wrong or that a proxy in front may read
// differently: Content-Length with Transfer-Encoding (a smuggling vector),
// a Content-Length that is not a plain decimal, or conflicting ones (400),
// one over `maxBody` (413, at once, without waiting for the body), and a
// transfer coding other than chunked (501).
std::optional<WireRefusal> screenRequestHead(std::string_view head, std::size_t maxBody);

// The reason phrase of the statuses screenRequestHead and the head limit answer.
const char* reasonPhrase(int status);

}  // namespace glserve
