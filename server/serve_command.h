// `glserve serve`: the render pool and the HTTP service, until SIGINT or SIGTERM.
#pragma once

#include "cli.h"

namespace glserve {

// Returns the exit code: 0 after a clean stop; throws on start-up failure.
int runServeCommand(const ServeCommand& command);

}  // namespace glserve
