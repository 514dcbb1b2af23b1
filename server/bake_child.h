// Runs `glserve bake` as a child process (posix_spawn) under a wall deadline, and says why it failed in words a client can act on.
#pragma once

#include <string>

#include "cli.h"

namespace glserve {

struct BakeOutcome {
    bool ok = false;
    std::string error;  // when not ok: "took longer than 60 s", "crashed (SIGSEGV)", or the bake's own reason
    double milliseconds = 0.0;
};

// Bakes `partsFolder`/`mainPart` into `outPath` in a child of this very
// binary, which limits its own memory and CPU (BakeLimits) before it reads a
// byte; the child is killed at limits.timeoutSeconds. Never throws for what
// the child does; throws std::runtime_error only if it cannot be started.
BakeOutcome bakeInChild(const std::string& partsFolder, const std::string& mainPart, const std::string& outPath,
                        const ModelLimits& modelLimits, const BakeLimits& limits);

}  // namespace glserve
