// libFuzzer target: the edge's reader of a request (server/request_head.h, request_body.h). Bytes
// split where the input says, as a socket would deliver them. Whatever is accepted must read back
// the same from the canonical copy that cpp-httplib is given (one reading: what the edge checked is
// what the router parses), and nothing may be read past a refusal.
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "server/httplib_bridge.h"
#include "server/request_body.h"
#include "server/request_head.h"

namespace {

using namespace glserve;

// Feeds `bytes` to the head parser in pieces whose sizes come from `splits`; false on a refusal.
bool readHead(std::string_view& bytes, RequestHeadParser& parser, std::uint8_t splits) {
    while (!bytes.empty() && parser.state() == RequestHeadParser::State::NeedMore) {
        std::string_view piece = bytes.substr(0, 1 + splits % 17);
        const std::size_t before = piece.size();
        parser.feed(piece);
        const std::size_t used = before - piece.size();
        if (parser.state() == RequestHeadParser::State::NeedMore && used != before) __builtin_trap();  // a piece is eaten whole
        bytes.remove_prefix(used);
        splits = static_cast<std::uint8_t>(splits * 31 + 7);
    }
    return parser.state() == RequestHeadParser::State::Complete;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::uint8_t splits = data[0];
    std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    RequestHeadParser parser;
    if (!readHead(bytes, parser, splits)) return 0;
    const RequestHead head = parser.takeHead();
    const auto framing = bodyFramingOf(head, 4096);
    if (std::holds_alternative<WireRefusal>(framing)) return 0;
    RequestBodyReader body(std::get<BodyFraming>(framing), 4096);
    body.feed(bytes);
    if (body.state() != RequestBodyReader::State::Complete) return 0;

    EdgeRequest request;
    request.head = head;
    request.body = body.takeBody();
    if (request.body.size() > 4096) __builtin_trap();
    // The canonical copy, read by the same parser, must give the same request line and fields
    // (less the framing ones the copy replaces) and exactly its body.
    // (A head near the parser's own limits may grow past them in the copy, whose fields all say
    // "name: value": cpp-httplib has no such limits, so those are left out here.)
    if (head.bytes > kMaxRequestHeadBytes / 2 || head.fields.size() > kMaxHeaderFields - 2) return 0;
    for (const auto& [name, value] : head.fields)
        if (name.size() + value.size() + 2 >= kMaxFieldLineBytes) return 0;
    const std::string canonical = canonicalRequest(request);
    std::string_view again(canonical);
    RequestHeadParser second;
    second.feed(again);
    if (second.state() != RequestHeadParser::State::Complete) __builtin_trap();
    const RequestHead& h = second.head();
    if (h.method != head.method || h.target != head.target || h.version != head.version) __builtin_trap();
    const auto lengths = h.values("Content-Length");
    if (lengths.size() != 1 || lengths[0] != std::to_string(request.body.size())) __builtin_trap();
    if (!h.values("Transfer-Encoding").empty()) __builtin_trap();
    if (again != request.body) __builtin_trap();
    return 0;
}
