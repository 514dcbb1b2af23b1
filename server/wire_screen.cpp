#include "wire_screen.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace glserve {
namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

bool namesEqual(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
}

// Client bytes quoted in an error message: printable ASCII only, and short.
std::string quoted(std::string_view value) {
    std::string out = "\"";
    for (char c : value.substr(0, 40)) out += (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') ? c : '?';
    return out + (value.size() > 40 ? "...\"" : "\"");
}

struct FramingHeaders {
    std::vector<std::string_view> contentLengths, transferEncodings;
};

FramingHeaders framingHeaders(std::string_view head) {
    FramingHeaders found;
    std::size_t at = head.find('\n');  // the request line carries no header
    while (at != std::string_view::npos && at + 1 < head.size()) {
        const std::size_t end = head.find('\n', at + 1);
        const std::string_view line = head.substr(at + 1, (end == std::string_view::npos ? head.size() : end) - at - 1);
        at = end;
        const std::size_t colon = line.find(':');
        if (colon == std::string_view::npos) continue;
        const std::string_view name = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
        if (namesEqual(name, "Content-Length")) found.contentLengths.push_back(value);
        if (namesEqual(name, "Transfer-Encoding")) found.transferEncodings.push_back(value);
    }
    return found;
}

std::optional<WireRefusal> screenContentLength(const std::vector<std::string_view>& values, std::size_t maxBody) {
    for (std::string_view v : values) {
        if (v.empty() || !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return WireRefusal{400, "Content-Length must be a decimal number of bytes, not " + quoted(v)};
        if (v != values.front()) return WireRefusal{400, "conflicting Content-Length headers; send one"};
    }
    const std::string_view digits = values.front();
    const std::size_t significant = digits.size() - std::min(digits.find_first_not_of('0'), digits.size());
    // Compared as text first: 99999999999999999999 does not fit in 64 bits.
    if (significant > 18 || std::stoull(std::string(digits)) > maxBody)
        return WireRefusal{413, "request body over the " + std::to_string(maxBody / 1024) + " KiB limit"};
    return std::nullopt;
}

}  // namespace

std::optional<WireRefusal> screenRequestHead(std::string_view head, std::size_t maxBody) {
    const FramingHeaders framing = framingHeaders(head);
    if (!framing.transferEncodings.empty() && !framing.contentLengths.empty())
        return WireRefusal{400, "a request may not carry both Content-Length and Transfer-Encoding (RFC 9112 6.1); send one"};
    for (std::string_view coding : framing.transferEncodings)
        if (!namesEqual(coding, "chunked"))
            return WireRefusal{501, "Transfer-Encoding " + quoted(coding) + " is not supported; send chunked or Content-Length"};
    if (!framing.contentLengths.empty()) return screenContentLength(framing.contentLengths, maxBody);
    return std::nullopt;
}

const char* reasonPhrase(int status) {
    switch (status) {
        case 400: return "Bad Request";
        case 413: return "Payload Too Large";
        case 431: return "Request Header Fields Too Large";
        case 501: return "Not Implemented";
        default: return "Error";
    }
}

}  // namespace glserve
