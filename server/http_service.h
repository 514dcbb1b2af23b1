// The HTTP routes (docs/api.md) on cpp-httplib's router: /render, the page, /models, /healthz, /metrics, /openapi.json.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "cli.h"
#include "encode_gate.h"
#include "metrics.h"
#include "connection_loop.h"
#include "model_catalog.h"
#include "model_registry.h"
#include "model_upload.h"
#include "render_pool.h"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace glserve {

class ConnectionLoop;
class RouterServer;

class HttpService {
public:
    // `registry`, `uploads` (null: --store none, no uploads) and `pool` must outlive the service.
    HttpService(const ServeCommand& options, ModelRegistry& registry, ModelUploads* uploads, RenderPool& pool);
    ~HttpService();

    // Binds host:port (port 0: any free one); throws if it cannot.
    int bind();
    // Serves until stop(); returns after in-flight requests are answered.
    void serve();
    // Stops accepting; safe from any thread, but a no-op before serve() is listening.
    void stop();
    bool listening() const;

private:
    void installRoutes();
    // CORS headers, preflights, and the bearer token; true when it answered the request itself.
    // Also gives every routed answer its X-Request-Id.
    bool screen(const httplib::Request& request, httplib::Response& response);
    // Unique per process and, by its random prefix, across restarts and replicas.
    std::string nextRequestId();
    void handleRender(const httplib::Request& request, httplib::Response& response);
    void handleUpload(const httplib::Request& request, httplib::Response& response);
    void handleModel(const httplib::Request& request, httplib::Response& response);
    void handleModelList(httplib::Response& response) const;
    // Where a request's body goes (EdgeLimits::bodyRoute): an upload to a file in the store, checked first.
    std::variant<std::monostate, StreamedBody, WireRefusal> routeBody(const RequestHead& head) const;
    void handleHealth(httplib::Response& response) const;

    ServeCommand options_;
    std::string rendererIdentity_;  // GL_RENDERER and GL_VERSION, part of every ETag
    ModelRegistry& registry_;
    ModelUploads* uploads_;
    RenderPool& pool_;
    EncodeGate encodeGate_;
    Metrics metrics_;
    const unsigned requestIdPrefix_;
    std::atomic<std::uint64_t> requestCount_{0};
    std::atomic<bool> draining_{false};  // stop() began: /healthz answers 503 "draining"
    std::unique_ptr<RouterServer> server_;
    std::unique_ptr<ConnectionLoop> edge_;
};

}  // namespace glserve
