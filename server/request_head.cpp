#include "request_head.h"

#include <algorithm>
#include <cctype>
#include <optional>

namespace glserve {
namespace {

// RFC 9110 5.6.2: the characters of a token (method, field name, coding name).
bool isTokenChar(unsigned char c) {
    if (std::isalnum(c)) return true;
    switch (c) {
        case '!': case '#': case '$': case '%': case '&': case '\'': case '*': case '+':
        case '-': case '.': case '^': case '_': case '`': case '|': case '~': return true;
        default: return false;
    }
}

// The methods the router knows; any other token is 501.
constexpr std::string_view kMethods[] = {"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "PATCH"};

bool isToken(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return isTokenChar(static_cast<unsigned char>(c)); });
}

// A field value's bytes: visible ASCII, space, tab and obs-text; no other control byte.
bool isFieldValueChar(unsigned char c) { return c == '\t' || (c >= 0x20 && c != 0x7f); }

// A request target's bytes: visible ASCII, nothing else (no space, no control, no obs-text).
bool isTargetChar(unsigned char c) { return c > 0x20 && c < 0x7f; }

std::string_view trimWhitespace(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

bool namesEqual(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
}

// The comma-separated elements of field values, trimmed; empty elements kept (they are errors where a list may not hold them).
std::vector<std::string_view> listElements(const std::vector<std::string_view>& values) {
    std::vector<std::string_view> out;
    for (std::string_view v : values) {
        std::size_t at = 0;
        while (true) {
            const std::size_t comma = v.find(',', at);
            out.push_back(trimWhitespace(v.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at)));
            if (comma == std::string_view::npos) break;
            at = comma + 1;
        }
    }
    return out;
}

bool hasToken(const std::vector<std::string_view>& values, std::string_view token) {
    const auto elements = listElements(values);
    return std::any_of(elements.begin(), elements.end(), [&](std::string_view e) { return namesEqual(e, token); });
}

std::optional<WireRefusal> checkHost(const RequestHead& head) {
    const auto hosts = head.values("Host");
    if (head.version == "HTTP/1.1" && hosts.size() != 1)
        return WireRefusal{400, hosts.empty() ? "an HTTP/1.1 request needs a Host header (RFC 9112 3.2)"
                                              : "more than one Host header; send one (RFC 9112 3.2)"};
    return std::nullopt;
}

std::variant<BodyFraming, WireRefusal> chunkedFraming(const RequestHead& head, const std::vector<std::string_view>& codings) {
    if (head.version != "HTTP/1.1")
        return WireRefusal{400, "Transfer-Encoding in an " + head.version + " request cannot be trusted (RFC 9112 6.1); send Content-Length"};
    const auto elements = listElements(codings);
    for (std::string_view coding : elements)
        if (!isToken(coding))
            return WireRefusal{400, "Transfer-Encoding " + quotedForError(coding) + " is not a coding name"};
    if (!namesEqual(elements.back(), "chunked"))
        return WireRefusal{400, "Transfer-Encoding must end with chunked, or the body's length is unknown (RFC 9112 6.3); send chunked or Content-Length"};
    for (std::size_t i = 0; i + 1 < elements.size(); ++i) {
        if (namesEqual(elements[i], "chunked")) return WireRefusal{400, "chunked may be applied once only, last (RFC 9112 7)"};
        return WireRefusal{501, "Transfer-Encoding " + quotedForError(elements[i]) +
                                    " is not supported; send the body chunked or with Content-Length, uncoded"};
    }
    return BodyFraming{BodyFraming::Kind::Chunked, 0};
}

std::variant<BodyFraming, WireRefusal> lengthFraming(const std::vector<std::string_view>& values, std::size_t maxBody) {
    std::string_view first;
    for (std::string_view v : listElements(values)) {
        if (v.empty() || !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return WireRefusal{400, "Content-Length must be a decimal number of bytes, not " + quotedForError(v)};
        const std::string_view digits = v.substr(std::min(v.find_first_not_of('0'), v.size() - 1));
        if (first.empty()) first = digits;
        else if (digits != first) return WireRefusal{400, "Content-Length given twice with different values; send one"};
    }
    // Compared as text first: 99999999999999999999 does not fit in 64 bits.
    const std::uint64_t length = first.size() > 18 ? UINT64_MAX : std::stoull(std::string(first));
    if (length > maxBody) return WireRefusal{413, "request body over the " + std::to_string(maxBody / 1024) + " KiB limit"};
    return BodyFraming{BodyFraming::Kind::Length, length};
}

}  // namespace

std::vector<std::string_view> RequestHead::values(std::string_view name) const {
    std::vector<std::string_view> out;
    for (const auto& [n, v] : fields)
        if (namesEqual(n, name)) out.push_back(v);
    return out;
}

RequestHeadParser::State RequestHeadParser::refuse(int status, std::string error) {
    refusal_ = WireRefusal{status, std::move(error)};
    return state_ = State::Refused;
}

RequestHeadParser::State RequestHeadParser::feed(std::string_view& input) {
    while (state_ == State::NeedMore && !input.empty()) {
        const char c = input.front();
        input.remove_prefix(1);
        if (++head_.bytes > kMaxRequestHeadBytes)
            return refuse(431, "request line and headers over the " + std::to_string(kMaxRequestHeadBytes / 1024) + " KiB limit");
        if (sawCR_) {
            sawCR_ = false;
            if (c != '\n') return refuse(400, "a bare CR in the request head; lines end in CRLF (RFC 9112 2.2)");
            acceptLine(line_);
            line_.clear();
            continue;
        }
        if (c == '\r') {
            sawCR_ = true;
        } else if (c == '\n') {
            return refuse(400, "a bare LF in the request head; lines end in CRLF (RFC 9112 2.2)");
        } else {
            if (!haveRequestLine_ && line_.size() >= kMaxRequestTargetBytes + 64)
                return refuse(414, "request target over the " + std::to_string(kMaxRequestTargetBytes) + " byte limit");
            if (haveRequestLine_ && line_.size() >= kMaxFieldLineBytes)
                return refuse(431, "a header line over the " + std::to_string(kMaxFieldLineBytes) + " byte limit");
            started_ = true;
            line_ += c;
        }
    }
    return state_;
}

RequestHeadParser::State RequestHeadParser::acceptLine(std::string_view line) {
    if (!haveRequestLine_) {
        // RFC 9112 2.2: a server should ignore an empty line or two before the request line.
        if (line.empty()) {
            head_.bytes = 0;
            return ++leadingEmptyLines_ > 2 ? refuse(400, "empty lines where the request line should be") : state_;
        }
        return acceptRequestLine(line);
    }
    if (line.empty()) return state_ = State::Complete;
    if (head_.fields.size() >= kMaxHeaderFields)
        return refuse(431, "more than " + std::to_string(kMaxHeaderFields) + " header fields");
    return acceptField(line);
}

RequestHeadParser::State RequestHeadParser::acceptRequestLine(std::string_view line) {
    const std::size_t firstSpace = line.find(' ');
    const std::size_t secondSpace = firstSpace == std::string_view::npos ? firstSpace : line.find(' ', firstSpace + 1);
    if (secondSpace == std::string_view::npos || line.find(' ', secondSpace + 1) != std::string_view::npos)
        return refuse(400, "the request line must be METHOD SP TARGET SP HTTP/1.1, single spaces");
    const std::string_view method = line.substr(0, firstSpace);
    const std::string_view target = line.substr(firstSpace + 1, secondSpace - firstSpace - 1);
    const std::string_view version = line.substr(secondSpace + 1);
    if (!isToken(method)) return refuse(400, "the method " + quotedForError(method) + " is not a token");
    if (std::find(std::begin(kMethods), std::end(kMethods), method) == std::end(kMethods))
        return refuse(501, "the method " + quotedForError(method) + " is not implemented here (GET, HEAD, POST, PUT, DELETE, OPTIONS, PATCH)");
    if (target.size() > kMaxRequestTargetBytes)
        return refuse(414, "request target over the " + std::to_string(kMaxRequestTargetBytes) + " byte limit");
    if (target.empty() || !std::all_of(target.begin(), target.end(), [](char c) { return isTargetChar(static_cast<unsigned char>(c)); }))
        return refuse(400, "the request target holds a byte that must be percent-encoded");
    if (target.front() != '/' && !(method == "OPTIONS" && target == "*"))
        return refuse(400, "the request target must be a path starting with /");
    if (version != "HTTP/1.1" && version != "HTTP/1.0") {
        if (version.rfind("HTTP/", 0) == 0) return refuse(505, "HTTP version " + quotedForError(version) + " is not supported; send HTTP/1.1");
        return refuse(400, "the request line must end with HTTP/1.1");
    }
    head_.method = method;
    head_.target = target;
    head_.version = version;
    haveRequestLine_ = true;
    return state_;
}

RequestHeadParser::State RequestHeadParser::acceptField(std::string_view line) {
    if (line.front() == ' ' || line.front() == '\t')
        return refuse(400, "a header line starting with whitespace (obs-fold, RFC 9112 5.2); send each field on one line");
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) return refuse(400, "a header line without a colon: " + quotedForError(line));
    const std::string_view name = line.substr(0, colon);
    if (name.empty()) return refuse(400, "a header line without a name before its colon");
    if (name.back() == ' ' || name.back() == '\t')
        return refuse(400, "whitespace between a header name and its colon (RFC 9112 5.1): " + quotedForError(name));
    if (!isToken(name)) return refuse(400, "the header name " + quotedForError(name) + " is not a token");
    const std::string_view value = trimWhitespace(line.substr(colon + 1));
    if (!std::all_of(value.begin(), value.end(), [](char c) { return isFieldValueChar(static_cast<unsigned char>(c)); }))
        return refuse(400, "a control byte in the value of " + quotedForError(name));
    head_.fields.emplace_back(name, value);
    return state_;
}

std::variant<BodyFraming, WireRefusal> bodyFramingOf(const RequestHead& head, std::size_t maxBody) {
    if (auto refusal = checkHost(head)) return *refusal;
    const auto codings = head.values("Transfer-Encoding"), lengths = head.values("Content-Length");
    if (!codings.empty() && !lengths.empty())
        return WireRefusal{400, "a request may not carry both Content-Length and Transfer-Encoding (RFC 9112 6.1); send one"};
    if (!codings.empty()) return chunkedFraming(head, codings);
    if (!lengths.empty()) return lengthFraming(lengths, maxBody);
    return BodyFraming{};
}

bool closesAfter(const RequestHead& head) {
    const auto connection = head.values("Connection");
    if (hasToken(connection, "close")) return true;
    return head.version == "HTTP/1.0" && !hasToken(connection, "keep-alive");
}

bool expectsContinue(const RequestHead& head) {
    const auto expect = head.values("Expect");
    return std::any_of(expect.begin(), expect.end(), [](std::string_view v) { return namesEqual(v, "100-continue"); });
}

std::string quotedForError(std::string_view value) {
    std::string out = "\"";
    for (char c : value.substr(0, 40)) out += (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') ? c : '?';
    return out + (value.size() > 40 ? "...\"" : "\"");
}

const char* reasonPhrase(int status) {
    switch (status) {
        case 100: return "Continue";
        case 400: return "Bad Request";
        case 408: return "Request Timeout";
        case 413: return "Payload Too Large";
        case 414: return "URI Too Long";
        case 431: return "Request Header Fields Too Large";
        case 501: return "Not Implemented";
        case 503: return "Service Unavailable";
        case 505: return "HTTP Version Not Supported";
        default: return "Error";
    }
}

}  // namespace glserve
