// Command-line parsing for `glserve render` and `glserve serve`, and the --help text.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "api_json.h"
#include "model/frame_spec.h"
#include "renderer/gl_context.h"
#include "codec/png_codec.h"
#include "model/model.h"

namespace glserve {

struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

struct CommonOptions {
    EglPlatform eglPlatform = EglPlatform::Auto;
    std::string meshPath;  // empty: the built-in house
    ModelLimits modelLimits;  // --max-model-bytes, --max-triangles, --max-texture-side, --max-node-depth, --max-gpu-bytes
};

// What a bake child may use; past any of it the child is stopped and the upload answered 422.
struct BakeLimits {
    int timeoutSeconds = 60;                   // wall clock, from its start (--bake-timeout-s)
    std::uint64_t memoryBytes = 2ull << 30;    // RLIMIT_AS (--bake-memory-bytes)
    int cpuSeconds = 60;                       // RLIMIT_CPU (--bake-cpu-s)
    // Test hook (--test-bake-fault): the child crashes (SIGSEGV), hangs, or
    // allocates until its memory limit stops it, instead of baking.
    enum class Fault { None, Crash, Hang, Allocate } fault = Fault::None;
};

struct RenderCommand {
    CommonOptions common;
    std::string requestPath = "-";  // "-": standard input
    std::string outPath;
    std::string modelPath;  // --model FILE (.gltf, .glb, .obj, .3ds, .stl, .ply): render it instead of the house
};

struct ServeCommand {
    CommonOptions common;
    std::vector<std::string> modelPaths;  // --models PATH, repeatable: folders or files for the catalog
    std::string host = "127.0.0.1";
    int port = 8080;
    int workers = 2;          // GL contexts; on llvmpipe the second has a display (a rasterizer) of its own: 1.43x (bench/results/load.md)
    // Renders waiting for a worker; beyond it, 503. 64 holds 64 busy clients
    // (about 0.2 s of work here); a small queue turns a hammering client into a
    // storm of 503s that leaves little CPU for frames (80 frames/s at queue 16).
    int queue = 64;
    int httpThreads = 0;      // handler threads; 0: the queue plus the workers plus 16
    int deadlineMs = 5000;    // a request that waited longer is answered 503, not rendered late
    // Encodes estimated above heavyEncodeMs (level 9 at 2048x2048: seconds)
    // hold one of heavyEncodes slots from render to encode, or are 503 at once:
    // they run on HTTP threads, outside the queue, and would take every core.
    int heavyEncodes = 1;
    int heavyEncodeMs = 100;
    // llvmpipe's rasterizer threads (LP_NUM_THREADS, unless already set): 0
    // rasterizes on the GL worker and leaves the other cores to PNG encoding,
    // 16% more frames/s at 8 connections than one thread per core (bench/results/load.md).
    int llvmpipeThreads = 0;
    RequestPolicy policy;     // pixel limits and the PNG defaults
    // A request head must arrive within this from its first byte; a body
    // within this plus the time its bytes take at minClientKiBPerSecond (408
    // and close); an answer within 5 s plus its bytes at that pace.
    int readTimeoutMs = 5000;
    int minClientKiBPerSecond = 64;  // the slowest pace a body or an answer may keep
    int keepAliveSeconds = 5;     // an idle connection (or a new one that sends nothing) is closed after this
    // Open connections at once (idle, reading, answering); past it new ones
    // wait in the kernel's backlog. Each holds at most ~112 KiB while read.
    int maxConnections = 1024;
    std::string authToken;    // non-empty: /render and /metrics need "Authorization: Bearer <token>"
    std::string corsOrigin;   // non-empty: the one origin that may call from a browser
    // GET /render answers may be reused this long without asking again
    // (Cache-Control max-age; 0: "no-cache", stored but revalidated with the
    // ETag every time). A frame's bytes follow from its URL alone, so an hour
    // is safe; a new --mesh or GL driver changes them only within the hour.
    int cacheMaxAgeSeconds = 3600;
    int faultEvery = 0;       // test hook: every Nth render fails as if the GL context were lost
    bool faultRebuild = false;  // test hook: and the context cannot be rebuilt after it
    // Uploaded models and the baked --models files live here (docs/operations
    // in docs/api.md); "none": no uploads (POST /models is 404) and no bake
    // cache. Default: $XDG_DATA_HOME/glserve, else ~/.local/share/glserve.
    std::string storePath;
    std::uint64_t maxUploadBytes = 64ull << 20;  // an upload's body; past it 413, as soon as it is passed
    std::uint64_t maxStoreBytes = 8ull << 30;    // the store's models together; an upload past it is 507
    BakeLimits bake;
};

// `glserve bake`: what a server runs as a child to turn an upload into a
// baked file, under limits of its own, so that a hostile file can cost only
// the child. Not for people: the server passes every flag.
struct BakeCommand {
    CommonOptions common;
    std::string partsFolder;  // the upload's parts, the only files the model may name
    std::string mainPart;     // the model file among them
    std::string outPath;      // the baked file to write
    BakeLimits limits;
};

// Writes a built-in texture as PNG (for peers and people who want to see it).
struct TextureCommand {
    TextureName name = TextureName::Brick;
    std::string outPath;
};

struct HelpCommand {
    std::string text;
};

using Command = std::variant<RenderCommand, ServeCommand, TextureCommand, BakeCommand, HelpCommand>;

// Throws UsageError with a message that says which flag is wrong.
Command parseCommandLine(const std::vector<std::string>& args);

std::string usageText();

}  // namespace glserve
