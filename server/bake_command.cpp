#include "bake_command.h"

#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <new>
#include <vector>

#include "codec/image_decode.h"
#include "render_version.h"
#include "store/baked_file.h"
#include "store/durable_file.h"
#include "store/sha256.h"

namespace glserve {
namespace {

// AddressSanitizer reserves terabytes of shadow memory: under it RLIMIT_AS
// would stop every bake, so the allocation fault counts its own bytes instead.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

void limitSelf(const BakeLimits& limits) {
    if (!kSanitized) {
        const rlimit memory{limits.memoryBytes, limits.memoryBytes};
        setrlimit(RLIMIT_AS, &memory);
    }
    // SIGXCPU at the soft limit, SIGKILL a second later should it be caught.
    const rlimit cpu{static_cast<rlim_t>(limits.cpuSeconds), static_cast<rlim_t>(limits.cpuSeconds) + 1};
    setrlimit(RLIMIT_CPU, &cpu);
    // It writes one file, no larger than its memory, and opens a handful.
    const rlimit fileSize{limits.memoryBytes, limits.memoryBytes};
    setrlimit(RLIMIT_FSIZE, &fileSize);
    const rlimit files{64, 64};
    setrlimit(RLIMIT_NOFILE, &files);
    // Nothing it runs may gain privileges (setuid binaries, file capabilities).
    prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0);
}

[[noreturn]] void allocateWithoutBound(std::uint64_t limit) {
    std::vector<std::unique_ptr<char[]>> blocks;
    std::uint64_t total = 0;
    for (;;) {
        constexpr std::size_t kBlock = 64u << 20;
        blocks.emplace_back(new char[kBlock]);
        blocks.back()[0] = 1;
        total += kBlock;
        if (kSanitized && total > limit) throw std::bad_alloc();
    }
}

void injectFault(const BakeLimits& limits) {
    switch (limits.fault) {
        case BakeLimits::Fault::None: return;
        case BakeLimits::Fault::Crash: std::raise(SIGSEGV); return;
        case BakeLimits::Fault::Hang:
            for (;;) ::pause();
        case BakeLimits::Fault::Allocate: allocateWithoutBound(limits.memoryBytes);
    }
}

// Every part, by name, with its SHA-256: what the baked file says it was made from.
std::vector<BakedSource> partsOf(const std::string& folder) {
    std::vector<BakedSource> sources;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder))
        if (entry.is_regular_file())
            sources.push_back({std::filesystem::relative(entry.path(), folder).generic_string(),
                               sha256Hex(readWholeFile(entry.path().string(), UINT64_MAX))});
    std::sort(sources.begin(), sources.end(), [](const BakedSource& a, const BakedSource& b) { return a.name < b.name; });
    return sources;
}

// The parts folder is the server's (a temporary name): messages and the
// baked bytes name the client's files by their names alone, so the same
// upload bakes to the same bytes wherever and whenever it is baked.
std::string withoutFolder(std::string text, const std::string& folder) {
    for (const std::string& prefix : {folder + "/", folder})
        for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix)) text.erase(at, prefix.size());
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
}

}  // namespace

int runBakeCommand(const BakeCommand& command) {
    limitSelf(command.limits);
    try {
        injectFault(command.limits);
        ModelLoadOptions options;
        options.limits = command.common.modelLimits;
        options.decodeImage = textureImageDecoder();
        options.root = command.partsFolder;  // references resolve among the parts, never above them
        Model model = loadModel(command.partsFolder + "/" + command.mainPart, options);
        model.name = command.mainPart;
        for (std::string& warning : model.warnings) warning = withoutFolder(warning, command.partsFolder);
        writeFileDurably(command.outPath, bakedFileBytes(model, partsOf(command.partsFolder), kRenderVersion));
        return 0;
    } catch (const std::bad_alloc&) {
        std::cerr << "bake failed: ran out of memory (the bake may use " << command.limits.memoryBytes << " bytes)\n";
        return 4;
    } catch (const std::exception& e) {
        std::cerr << "bake failed: " << withoutFolder(e.what(), command.partsFolder) << "\n";
        return 1;
    }
}

}  // namespace glserve
