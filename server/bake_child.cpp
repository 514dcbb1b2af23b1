#include "bake_child.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace glserve {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> childArguments(const std::string& partsFolder, const std::string& mainPart, const std::string& outPath,
                                        const ModelLimits& m, const BakeLimits& limits) {
    std::vector<std::string> args = {"glserve", "bake", "--parts", partsFolder, "--main", mainPart, "--out", outPath,
                                     "--max-model-bytes", std::to_string(m.maxFileBytes),
                                     "--max-triangles", std::to_string(m.maxTriangles),
                                     "--max-texture-side", std::to_string(m.maxTextureSide),
                                     "--max-node-depth", std::to_string(m.maxNodeDepth),
                                     "--max-gpu-bytes", std::to_string(m.maxGpuBytes),
                                     "--bake-timeout-s", std::to_string(limits.timeoutSeconds),
                                     "--bake-cpu-s", std::to_string(limits.cpuSeconds),
                                     "--bake-memory-bytes", std::to_string(limits.memoryBytes)};
    const char* fault = limits.fault == BakeLimits::Fault::Crash      ? "crash"
                        : limits.fault == BakeLimits::Fault::Hang     ? "hang"
                        : limits.fault == BakeLimits::Fault::Allocate ? "allocate"
                                                                      : nullptr;
    if (fault) args.insert(args.end(), {"--test-bake-fault", fault});
    return args;
}

// The child's reason: its last "bake failed: " line.
std::string reasonFrom(const std::string& output) {
    const std::string marker = "bake failed: ";
    const auto at = output.rfind(marker);
    if (at == std::string::npos) return {};
    std::string reason = output.substr(at + marker.size());
    if (const auto end = reason.find('\n'); end != std::string::npos) reason.resize(end);
    return reason;
}

// A build under AddressSanitizer turns the child's fatal signal into a report
// and exit status 1: its kind is the crash's reason there.
std::string sanitizerReason(const std::string& output) {
    const std::string marker = "ERROR: AddressSanitizer: ";
    const auto at = output.find(marker);
    if (at == std::string::npos) return {};
    std::string kind = output.substr(at + marker.size(), output.find_first_of(" \n", at + marker.size()) - at - marker.size());
    return kind == "SEGV" ? "crashed (SIGSEGV)" : "crashed (AddressSanitizer: " + kind + ")";
}

std::string describeSignal(int signal, const BakeLimits& limits) {
    if (signal == SIGXCPU) return "used more than its " + std::to_string(limits.cpuSeconds) + " s of CPU";
    const char* name = sigabbrev_np(signal);
    return std::string("crashed (SIG") + (name ? name : std::to_string(signal).c_str()) + ")";
}

}  // namespace

BakeOutcome bakeInChild(const std::string& partsFolder, const std::string& mainPart, const std::string& outPath,
                        const ModelLimits& modelLimits, const BakeLimits& limits) {
    const auto start = Clock::now();
    int pipeFds[2];
    if (::pipe2(pipeFds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("bake: cannot make a pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, pipeFds[1], 2);
    std::vector<std::string> args = childArguments(partsFolder, mainPart, outPath, modelLimits, limits);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    // No environment: the child parses hostile bytes, and the server's holds its token (GLSERVE_TOKEN).
    char* noEnvironment[] = {nullptr};
    const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), noEnvironment);
    posix_spawn_file_actions_destroy(&actions);
    ::close(pipeFds[1]);
    if (spawned != 0) {
        ::close(pipeFds[0]);
        throw std::runtime_error(std::string("bake: cannot start the child: ") + std::strerror(spawned));
    }

    const auto deadline = start + std::chrono::seconds(limits.timeoutSeconds);
    std::string output;  // its stderr, the last 16 KiB
    bool open = true, timedOut = false;
    int status = 0;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) {
            timedOut = true;
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            break;
        }
        if (open) {
            pollfd p{pipeFds[0], POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000))) > 0) {
                char buffer[4096];
                const ssize_t n = ::read(pipeFds[0], buffer, sizeof buffer);
                if (n > 0) {
                    output.append(buffer, static_cast<std::size_t>(n));
                    if (output.size() > 16384) output.erase(0, output.size() - 16384);
                } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
                    open = false;
                }
            }
        } else {
            ::usleep(2000);  // stderr closed: it is exiting (or hangs with it closed, until the deadline)
        }
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid) {
            // What it wrote last may still be in the pipe.
            char buffer[4096];
            for (ssize_t n; open && (n = ::read(pipeFds[0], buffer, sizeof buffer)) > 0;) output.append(buffer, static_cast<std::size_t>(n));
            break;
        }
    }
    ::close(pipeFds[0]);

    BakeOutcome outcome;
    outcome.milliseconds = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (timedOut) {
        outcome.error = "took longer than " + std::to_string(limits.timeoutSeconds) + " s to bake (--bake-timeout-s)";
    } else if (WIFSIGNALED(status)) {
        outcome.error = describeSignal(WTERMSIG(status), limits);
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        outcome.ok = true;
    } else {
        std::string reason = reasonFrom(output);
        if (reason.empty()) reason = sanitizerReason(output);
        outcome.error = reason.empty() ? "the bake failed with exit status " + std::to_string(WEXITSTATUS(status)) : reason;
    }
    return outcome;
}

}  // namespace glserve
