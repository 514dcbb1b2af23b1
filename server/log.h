// One-line, timestamped log messages on stderr, safe from any thread.
#pragma once

#include <string_view>

namespace glserve {

void logLine(std::string_view level, std::string_view message);
inline void logInfo(std::string_view message) { logLine("info", message); }
inline void logWarning(std::string_view message) { logLine("warn", message); }
inline void logError(std::string_view message) { logLine("error", message); }

}  // namespace glserve
