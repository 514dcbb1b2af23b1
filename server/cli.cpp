#include "cli.h"

#include <charconv>
#include <cstdlib>
#include <functional>
#include <map>

namespace glserve {
namespace {

int parseInt(const std::string& flag, const std::string& value, long long lo, long long hi) {
    long long v = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || end != value.data() + value.size() || v < lo || v > hi)
        throw UsageError(flag + " wants a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
                         ", not \"" + value + "\"");
    return static_cast<int>(v);
}

long long parseLong(const std::string& flag, const std::string& value, long long lo, long long hi) {
    long long v = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || end != value.data() + value.size() || v < lo || v > hi)
        throw UsageError(flag + " wants a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
}

using Handlers = std::map<std::string, std::function<void(const std::string&)>>;

// --flag value and --flag=value; every flag takes a value.
void parseFlags(const std::vector<std::string>& args, std::size_t first, const Handlers& handlers) {
    for (std::size_t i = first; i < args.size(); ++i) {
        std::string flag = args[i], value;
        const auto eq = flag.find('=');
        if (eq != std::string::npos) {
            value = flag.substr(eq + 1);
            flag = flag.substr(0, eq);
        } else {
            if (i + 1 >= args.size()) throw UsageError(flag + " needs a value");
            value = args[++i];
        }
        const auto it = handlers.find(flag);
        if (it == handlers.end()) throw UsageError("unknown flag " + flag + " (see glserve --help)");
        it->second(value);
    }
}

void addCommon(Handlers& handlers, CommonOptions& common) {
    handlers["--egl-platform"] = [&](const std::string& v) {
        const auto p = parseEglPlatform(v);
        if (!p) throw UsageError("--egl-platform wants auto, device or surfaceless, not \"" + v + "\"");
        common.eglPlatform = *p;
    };
    handlers["--mesh"] = [&](const std::string& v) { common.meshPath = v; };
    ModelLimits& limits = common.modelLimits;
    handlers["--max-model-bytes"] = [&](const std::string& v) {
        limits.maxFileBytes = static_cast<std::uint64_t>(parseLong("--max-model-bytes", v, 1, 1LL << 40));
    };
    handlers["--max-triangles"] = [&](const std::string& v) {
        limits.maxTriangles = static_cast<std::uint64_t>(parseLong("--max-triangles", v, 1, 1LL << 32));
    };
    handlers["--max-texture-side"] = [&](const std::string& v) { limits.maxTextureSide = parseInt("--max-texture-side", v, 1, 16384); };
    handlers["--max-node-depth"] = [&](const std::string& v) { limits.maxNodeDepth = parseInt("--max-node-depth", v, 1, 4096); };
    handlers["--max-gpu-bytes"] = [&](const std::string& v) {
        limits.maxGpuBytes = static_cast<std::uint64_t>(parseLong("--max-gpu-bytes", v, 1, 1LL << 40));
    };
}

// $XDG_DATA_HOME/glserve, else ~/.local/share/glserve (the XDG base directory rule), else none.
std::string defaultStorePath() {
    if (const char* data = std::getenv("XDG_DATA_HOME"); data && *data == '/') return std::string(data) + "/glserve";
    if (const char* home = std::getenv("HOME"); home && *home == '/') return std::string(home) + "/.local/share/glserve";
    return "none";
}

void addBakeLimits(Handlers& handlers, BakeLimits& limits) {
    handlers["--bake-timeout-s"] = [&](const std::string& v) { limits.timeoutSeconds = parseInt("--bake-timeout-s", v, 1, 3600); };
    handlers["--bake-cpu-s"] = [&](const std::string& v) { limits.cpuSeconds = parseInt("--bake-cpu-s", v, 1, 3600); };
    handlers["--bake-memory-bytes"] = [&](const std::string& v) {
        limits.memoryBytes = static_cast<std::uint64_t>(parseLong("--bake-memory-bytes", v, 64LL << 20, 1LL << 40));
    };
    handlers["--test-bake-fault"] = [&](const std::string& v) {
        if (v == "crash") limits.fault = BakeLimits::Fault::Crash;
        else if (v == "hang") limits.fault = BakeLimits::Fault::Hang;
        else if (v == "allocate") limits.fault = BakeLimits::Fault::Allocate;
        else throw UsageError("--test-bake-fault wants crash, hang or allocate, not \"" + v + "\"");
    };
}

RenderCommand parseRender(const std::vector<std::string>& args) {
    RenderCommand command;
    Handlers handlers;
    addCommon(handlers, command.common);
    handlers["--request"] = [&](const std::string& v) { command.requestPath = v; };
    handlers["--out"] = [&](const std::string& v) { command.outPath = v; };
    handlers["--model"] = [&](const std::string& v) { command.modelPath = v; };
    parseFlags(args, 1, handlers);
    if (command.outPath.empty()) throw UsageError("render needs --out FILE.png (or FILE.jpg with \"format\": \"jpeg\")");
    return command;
}

ServeCommand parseServe(const std::vector<std::string>& args) {
    ServeCommand command;
    if (const char* token = std::getenv("GLSERVE_TOKEN"); token && *token) command.authToken = token;
    Handlers handlers;
    addCommon(handlers, command.common);
    handlers["--host"] = [&](const std::string& v) { command.host = v; };
    handlers["--models"] = [&](const std::string& v) { command.modelPaths.push_back(v); };
    handlers["--port"] = [&](const std::string& v) { command.port = parseInt("--port", v, 0, 65535); };
    handlers["--workers"] = [&](const std::string& v) { command.workers = parseInt("--workers", v, 1, 64); };
    handlers["--queue"] = [&](const std::string& v) { command.queue = parseInt("--queue", v, 1, 100000); };
    handlers["--http-threads"] = [&](const std::string& v) { command.httpThreads = parseInt("--http-threads", v, 1, 1024); };
    handlers["--llvmpipe-threads"] = [&](const std::string& v) {
        command.llvmpipeThreads = parseInt("--llvmpipe-threads", v, 0, 64);
    };
    handlers["--deadline-ms"] = [&](const std::string& v) { command.deadlineMs = parseInt("--deadline-ms", v, 1, 600000); };
    handlers["--heavy-encodes"] = [&](const std::string& v) { command.heavyEncodes = parseInt("--heavy-encodes", v, 1, 64); };
    handlers["--heavy-encode-ms"] = [&](const std::string& v) {
        command.heavyEncodeMs = parseInt("--heavy-encode-ms", v, 1, 600000);
    };
    handlers["--max-pixels"] = [&](const std::string& v) {
        command.policy.maxPixels = parseLong("--max-pixels", v, 1, 4096LL * 4096);
    };
    handlers["--png-level"] = [&](const std::string& v) { command.policy.png.level = parseInt("--png-level", v, 0, 9); };
    handlers["--png-filter"] = [&](const std::string& v) {
        const auto f = parsePngFilter(v);
        if (!f) throw UsageError("--png-filter wants none, sub, up, avg, paeth or all, not \"" + v + "\"");
        command.policy.png.filter = *f;
    };
    handlers["--read-timeout-ms"] = [&](const std::string& v) {
        command.readTimeoutMs = parseInt("--read-timeout-ms", v, 10, 600000);
    };
    handlers["--keep-alive-s"] = [&](const std::string& v) { command.keepAliveSeconds = parseInt("--keep-alive-s", v, 1, 3600); };
    handlers["--max-connections"] = [&](const std::string& v) {
        command.maxConnections = parseInt("--max-connections", v, 1, 1000000);
    };
    handlers["--min-client-kib-s"] = [&](const std::string& v) {
        command.minClientKiBPerSecond = parseInt("--min-client-kib-s", v, 1, 1 << 20);
    };
    handlers["--auth-token"] = [&](const std::string& v) {
        if (v.empty()) throw UsageError("--auth-token must not be empty");
        command.authToken = v;
    };
    handlers["--cors-origin"] = [&](const std::string& v) {
        if (v == "*" || v.find("://") == std::string::npos)
            throw UsageError("--cors-origin wants one origin such as https://example.org, not \"" + v + "\"");
        command.corsOrigin = v;
    };
    handlers["--cache-max-age"] = [&](const std::string& v) {
        command.cacheMaxAgeSeconds = parseInt("--cache-max-age", v, 0, 31536000);
    };
    handlers["--fault-every"] = [&](const std::string& v) { command.faultEvery = parseInt("--fault-every", v, 1, 1000000); };
    handlers["--fault-rebuild"] = [&](const std::string& v) {
        if (v != "fail") throw UsageError("--fault-rebuild takes the word fail");
        command.faultRebuild = true;
    };
    handlers["--png-engine"] = [&](const std::string& v) {
        const auto e = parsePngEngine(v);
        if (!e) throw UsageError("--png-engine wants fast, libdeflate or libpng, not \"" + v + "\"");
        command.policy.png.engine = *e;
    };
    command.storePath = defaultStorePath();
    handlers["--store"] = [&](const std::string& v) {
        if (v.empty()) throw UsageError("--store wants a folder, or none");
        command.storePath = v;
    };
    handlers["--max-upload-bytes"] = [&](const std::string& v) {
        command.maxUploadBytes = static_cast<std::uint64_t>(parseLong("--max-upload-bytes", v, 1024, 1LL << 36));
    };
    handlers["--max-store-bytes"] = [&](const std::string& v) {
        command.maxStoreBytes = static_cast<std::uint64_t>(parseLong("--max-store-bytes", v, 1, 1LL << 50));
    };
    addBakeLimits(handlers, command.bake);
    parseFlags(args, 1, handlers);
    return command;
}

BakeCommand parseBake(const std::vector<std::string>& args) {
    BakeCommand command;
    Handlers handlers;
    addCommon(handlers, command.common);
    addBakeLimits(handlers, command.limits);
    handlers["--parts"] = [&](const std::string& v) { command.partsFolder = v; };
    handlers["--main"] = [&](const std::string& v) { command.mainPart = v; };
    handlers["--out"] = [&](const std::string& v) { command.outPath = v; };
    parseFlags(args, 1, handlers);
    if (command.partsFolder.empty() || command.mainPart.empty() || command.outPath.empty())
        throw UsageError("bake needs --parts FOLDER --main NAME --out FILE (a server runs it; see POST /models)");
    return command;
}

TextureCommand parseTexture(const std::vector<std::string>& args) {
    if (args.size() < 2) throw UsageError("texture needs a name: brick, wood or none");
    TextureCommand command;
    const auto name = parseTextureName(args[1]);
    if (!name) throw UsageError("texture wants brick, wood or none, not \"" + args[1] + "\"");
    command.name = *name;
    Handlers handlers;
    handlers["--out"] = [&](const std::string& v) { command.outPath = v; };
    parseFlags(args, 2, handlers);
    if (command.outPath.empty()) throw UsageError("texture needs --out FILE.png");
    return command;
}

}  // namespace

std::string usageText() {
    return R"(glserve: renders the paper's Phong-shaded, textured house in headless OpenGL ES and serves PNG frames.

Usage:
  glserve serve  [flags]                      serve HTTP (POST/GET /render, GET /, /models, POST /models, /healthz, /metrics, /openapi.json)
  glserve render --request FILE|- --out FILE.png|FILE.jpg [--model FILE] [flags]
                                              render one frame from a JSON request (docs/api.md);
                                              --model: of a .gltf, .glb, .obj, .3ds, .stl or .ply file instead of the house
  glserve texture brick|wood|none --out FILE.png
                                              write a built-in texture (row 0 of the file is t = 1)
  glserve bake --parts FOLDER --main NAME --out FILE
                                              bake one upload (what serve runs as a child for POST /models)
  glserve --help

Flags for both:
  --egl-platform auto|device|surfaceless      auto: a GPU via EGL_EXT_platform_device, else Mesa surfaceless
  --mesh FILE                                 a mesh in the paper's JSON format instead of the built-in house
  --max-model-bytes N                         largest model file, and each file it names (default 268435456)
  --max-triangles N                           most triangles a model may draw (default 4000000)
  --max-texture-side N                        widest model texture, texels (default 8192)
  --max-node-depth N                          deepest glTF or 3DS keyframer node nesting (default 64)
  --max-gpu-bytes N                           GPU memory for a model, and for all of serve's together
                                              (default 1073741824)

Flags for serve:
  --models PATH        a folder (every .gltf, .glb, .obj, .3ds, .stl, .ply below it, named by its path there without
                       the extension) or a file (named by its name); repeatable. GET /models lists
                       them and each refused file with its reason; "house" is always there
  --host ADDR          listen address (default 127.0.0.1; 0.0.0.0 exposes the service)
  --port N             listen port (default 8080; 0 picks a free port and logs it)
  --workers N          GL worker threads, one EGL context each (default 2; on llvmpipe two
                       displays, so two frames rasterize at once)
  --queue N            renders that may wait for a worker; beyond that 503 + Retry-After (default 64)
  --deadline-ms N      a render that waited longer is answered 503 instead (default 5000)
  --heavy-encodes N    encodes estimated over --heavy-encode-ms that may run at once (default 1);
                       more are answered 503 + Retry-After before they render
  --heavy-encode-ms N  what makes an encode heavy (default 100: level 9 at 2048x2048 is ~2 s, the
                       default 512x512 frame ~0.5 ms)
  --http-threads N     threads that handle whole requests (default queue + workers + 16); reading
                       and writing are one event loop's, so idle and slow clients hold none
  --keep-alive-s N     close idle connections, and new ones that send nothing, after N s (default 5)
  --llvmpipe-threads N Mesa llvmpipe rasterizer threads (default 0: rasterize on the GL worker, encode
                       on the other cores; LP_NUM_THREADS in the environment wins); no effect on a GPU
  --max-pixels N       largest width*height accepted (default 4194304; each side at most 4096)
  --read-timeout-ms N  a request head must arrive within N ms of its first byte; a body within N ms
                       plus the time its bytes so far take at --min-client-kib-s; else 408 and
                       close (default 5000)
  --min-client-kib-s N the slowest pace a body or an answer may keep after its first N ms (default
                       64 KiB/s; an answer has 5 s plus its bytes so far at this pace, then closes)
  --max-connections N  open connections at once (default 1024); beyond, the kernel's backlog holds
                       new ones; each holds at most ~112 KiB while its request is read
  --auth-token T       /render and /metrics require "Authorization: Bearer T" (or set GLSERVE_TOKEN);
                       the page takes it from its address: http://host:port/#token=T
  --cors-origin O      let pages from origin O (https://example.org) call the API; default: none
  --cache-max-age S    GET /render answers say "Cache-Control: public, max-age=S" (default 3600; 0:
                       "no-cache", revalidate by ETag every time; with --auth-token "private"); POST
                       answers always say "no-cache"
  --png-level 0..9     zlib level for frames whose request does not say (default 1)
  --png-filter F       none|sub|up|avg|paeth|all (default none)
  --png-engine E       fast (default: our SIMD encoder for level 1 + filter none, other levels and
                       filters go to libdeflate), libdeflate (own filter pass + libdeflate) or libpng

  --store DIR|none     where uploaded models (POST /models) and the baked --models files are kept
                       (default $XDG_DATA_HOME/glserve, else ~/.local/share/glserve); none: no uploads
                       (POST /models answers 404) and every start bakes the --models files again
  --max-upload-bytes N largest upload body (default 67108864); past it 413 at once
  --max-store-bytes N  most the stored models may hold together (default 8589934592); past it an
                       upload is 507 (nothing stored is deleted to make room)
  --bake-timeout-s N   an upload's bake (a child process) may take N s of wall time (default 60)
  --bake-cpu-s N       and N s of CPU (RLIMIT_CPU, default 60)
  --bake-memory-bytes N  and N bytes of address space (RLIMIT_AS, default 2147483648); past any
                       of them the upload is answered 422 with the reason

Flags for testing serve (faults injected on purpose; never in production):
  --fault-every N      every Nth render fails as a lost GL context would
  --fault-rebuild fail and rebuilding the context fails too (the worker retires)
  --test-bake-fault crash|hang|allocate   every upload's bake child crashes, hangs, or
                       allocates until its memory limit stops it
)";
}

Command parseCommandLine(const std::vector<std::string>& args) {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") return HelpCommand{usageText()};
    for (const auto& a : args)
        if (a == "--help" || a == "-h") return HelpCommand{usageText()};
    if (args[0] == "render") return parseRender(args);
    if (args[0] == "serve") return parseServe(args);
    if (args[0] == "texture") return parseTexture(args);
    if (args[0] == "bake") return parseBake(args);
    throw UsageError("unknown command \"" + args[0] + "\" (commands: serve, render, texture, bake; see glserve --help)");
}

}  // namespace glserve
