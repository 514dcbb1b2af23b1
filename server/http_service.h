// The HTTP routes (docs/api.md) on cpp-httplib's router: /render, the page, /models, /healthz, /metrics, /openapi.json.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "cli.h"
#include "encode_gate.h"
#include "metrics.h"
#include "model_catalog.h"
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
    // `catalog` and `pool` must outlive the service.
    HttpService(const ServeCommand& options, const ModelCatalog& catalog, RenderPool& pool);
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
    void handleHealth(httplib::Response& response) const;

    ServeCommand options_;
    std::string rendererIdentity_;  // GL_RENDERER and GL_VERSION, part of every ETag
    const ModelCatalog& catalog_;
    RenderPool& pool_;
    EncodeGate encodeGate_;
    Metrics metrics_;
    const unsigned requestIdPrefix_;
    std::atomic<std::uint64_t> requestCount_{0};
    std::unique_ptr<RouterServer> server_;
    std::unique_ptr<ConnectionLoop> edge_;
};

}  // namespace glserve
