#include "serve_command.h"

#include <malloc.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>

#include "codec/image_decode.h"
#include "http_service.h"
#include "log.h"
#include "renderer/heap_tuning.h"
#include "model_catalog.h"
#include "model_registry.h"
#include "model_upload.h"
#include "render_pool.h"
#include "scene_setup.h"
#include "render_version.h"
#include "store/bake_cache.h"
#include "store/model_store.h"

namespace glserve {
namespace {

std::atomic<int> g_stopSignal{0};  // set by the signal handler, read by the watcher thread

extern "C" void onStopSignal(int signal) { g_stopSignal.store(signal); }

const char* signalName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

// A signal that came while starting up: there is nothing in flight to finish.
bool stopRequestedDuringStartUp() {
    const int signal = g_stopSignal.load();
    if (signal == 0) return false;
    logInfo(std::string("received ") + signalName(signal) + " during start-up; stopped cleanly");
    return true;
}

void installStopHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGPIPE, SIG_IGN);  // a client that hung up must not kill the server
}

// The store (--store), its leftovers swept; null for --store none.
std::unique_ptr<ModelStore> openStore(const ServeCommand& command) {
    if (command.storePath == "none") {
        logInfo("store: none (--store none): uploads are off and --models files are baked at every start");
        return nullptr;
    }
    auto store = std::make_unique<ModelStore>(command.storePath, command.maxStoreBytes);
    const std::vector<std::string> swept = store->sweep();
    std::string names;
    for (const auto& name : swept) names += (names.empty() ? "" : ", ") + name;
    logInfo("store: " + command.storePath + " (" + std::to_string(store->list().size()) + " uploaded models, " +
            std::to_string(store->usedBytes()) + " of " + std::to_string(store->maxBytes()) + " bytes used)" +
            (swept.empty() ? "" : "; swept " + std::to_string(swept.size()) + " leftover(s) of interrupted uploads: " + names));
    return store;
}

}  // namespace

int runServeCommand(const ServeCommand& command) {
    installStopHandlers();
    // 128 connection threads would each grow a malloc arena of their own and
    // keep it; two arenas hold the RSS down at no measurable cost (351 vs 353 frames/s).
    mallopt(M_ARENA_MAX, 2);
    // Before EGL loads Mesa: llvmpipe reads it once.
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", std::to_string(command.llvmpipeThreads).c_str(), 1);
    logInfo(std::string("llvmpipe rasterizer threads (LP_NUM_THREADS): ") + std::getenv("LP_NUM_THREADS"));
    // Loaded and validated before any GL: a refused file costs one log line, never the server.
    ModelLoadOptions modelOptions;
    modelOptions.limits = command.common.modelLimits;
    modelOptions.decodeImage = textureImageDecoder();
    std::unique_ptr<ModelStore> store = openStore(command);
    std::optional<BakeCache> bakeCache;
    if (store) bakeCache.emplace(store->root() + "/cache", std::string(kRenderVersion));
    const ModelCatalog catalog =
        ModelCatalog::load(loadHouse(command.common.meshPath, modelOptions.limits),
                           command.common.meshPath.empty() ? "built-in" : command.common.meshPath, command.modelPaths, modelOptions,
                           bakeCache ? &*bakeCache : nullptr);
    if (!command.modelPaths.empty())
        logInfo("models: " + std::to_string(catalog.entries().size() - 1) + " loaded beside the house, " +
                std::to_string(catalog.refused().size()) + " refused (GET /models lists them)");
    if (stopRequestedDuringStartUp()) return 0;
    const auto startupBegin = std::chrono::steady_clock::now();
    // The house only: every other model is uploaded to a worker on its first frame there.
    RenderPool pool(openDisplay(command.common.eglPlatform), {&catalog.entries().front()->model}, command.workers, command.queue,
                    command.faultEvery, command.faultRebuild, command.common.modelLimits.maxGpuBytes);
    if (command.faultEvery > 0) logWarning("--fault-every " + std::to_string(command.faultEvery) + ": renders will fail on purpose (testing)");
    const auto startupMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - startupBegin).count();
    logInfo("GL_RENDERER " + pool.glRenderer() + ", GL_VERSION " + pool.glVersion() + "; " +
            std::to_string(pool.workers()) + " worker(s) ready in " + std::to_string(static_cast<int>(startupMs)) + " ms");

    if (stopRequestedDuringStartUp()) return 0;
    ModelRegistry registry(catalog, store.get(), std::string(kRenderVersion), command.common.modelLimits.maxGpuBytes);
    std::unique_ptr<ModelUploads> uploads;
    if (store) {
        uploads = std::make_unique<ModelUploads>(*store, registry, command.common.modelLimits, command.bake, std::string(kRenderVersion));
        registry.setRebake([&uploads](const std::string& id) { uploads->rebake(id); });
    }
    HttpService service(command, registry, uploads.get(), pool);
    const int port = service.bind();
    // Parseable: with --port 0 this is how a supervisor or a test learns the port.
    logInfo("listening on " + command.host + " port " + std::to_string(port));
    if (!command.authToken.empty()) logInfo("/render and /metrics require a bearer token");
    if (command.host != "127.0.0.1" && command.host != "localhost" && command.authToken.empty())
        logWarning("listening on " + command.host + " without --auth-token: anyone who reaches it can render");
    logInfo("serving http://" + command.host + ":" + std::to_string(port) + "/ (queue " + std::to_string(command.queue) +
            ", deadline " + std::to_string(command.deadlineMs) + " ms)");

    std::atomic<bool> serving{true};
    std::thread watcher([&] {
        // Every few seconds, hand the pages that freed frames and PNG strings
        // leave in malloc's arenas back to the kernel: the RSS then follows
        // what is in use, not the worst moment so far.
        auto lastTrim = std::chrono::steady_clock::now();
        const bool trim = heapTuningEnabled("trim");
        while (serving.load() && g_stopSignal.load() == 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (trim && std::chrono::steady_clock::now() - lastTrim > std::chrono::seconds(5)) {
                malloc_trim(0);
                lastTrim = std::chrono::steady_clock::now();
            }
        }
        if (const int signal = g_stopSignal.load()) {
            logInfo(std::string("received ") + signalName(signal) + ": no new connections; finishing the requests in flight");
            // cpp-httplib ignores stop() until listening has begun, and the
            // signal may have come between the start-up checks and serve().
            while (serving.load() && !service.listening()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
            service.stop();
        }
    });
    service.serve();  // returns once stopped and every connection thread has finished
    serving.store(false);
    watcher.join();
    pool.shutdown();
    logInfo("stopped cleanly");
    return 0;
}

}  // namespace glserve
