// `glserve bake`: one upload turned into a baked file, in a child process that puts its own limits on itself first.
#pragma once

#include "cli.h"

namespace glserve {

// Exit status 0: the baked file is written. Otherwise the last line on
// standard error is "bake failed: REASON" (1: the model is refused, 4: out of
// memory); a crash or a limit's signal ends it without one.
int runBakeCommand(const BakeCommand& command);

}  // namespace glserve
