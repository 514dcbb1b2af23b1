// The contract served at GET /openapi.json: docs/openapi.yaml, embedded at build time, as JSON.
#pragma once

#include <string>

namespace glserve {

// The document as JSON text, converted once; throws std::runtime_error if the
// embedded YAML does not parse (a build that ships a broken contract fails at start).
const std::string& openApiJson();

}  // namespace glserve
