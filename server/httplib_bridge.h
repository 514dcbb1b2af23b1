// cpp-httplib as the router behind the edge: a request the edge has read, replayed to it in canonical form.
#pragma once

#include <string>

#include <httplib.h>

#include "connection_loop.h"

namespace glserve {

// cpp-httplib's routes, handlers and answer writer, without its own reading
// of the wire: the edge (ConnectionLoop) reads every request once, strictly,
// and hands cpp-httplib bytes it wrote itself, which cpp-httplib cannot read
// otherwise than the edge did.
class RouterServer : public httplib::Server {
public:
    // Routes `request` and returns the answer's bytes.
    EdgeAnswer answer(const EdgeRequest& request);
};

// The request in the one form cpp-httplib is given: the request line as
// read, each field as "Name: value", the framing fields replaced by the
// decoded body's Content-Length (Expect, answered by the edge, and the
// hop-by-hop Connection, decided by it, left out; so is a streamed body's
// Content-Type, which its route reads from the head).
std::string canonicalRequest(const EdgeRequest& request);

}  // namespace glserve
