#include "http_service.h"

#include <httplib.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "access_control.h"
#include "api_json.h"
#include "connection_loop.h"
#include "embedded_web.h"
#include "frame_encoding.h"
#include "frame_etag.h"
#include "httplib_bridge.h"
#include "log.h"
#include "multipart_body.h"
#include "store/durable_file.h"
#include "openapi_document.h"
#include "render_version.h"

namespace glserve {

using nlohmann::json;

// Every body the routes take is a render request: JSON of a few hundred bytes.
constexpr std::size_t kMaxRenderBodyBytes = 64 * 1024;

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void sendError(httplib::Response& response, int status, const std::string& message, const std::string& field = "") {
    response.status = status;
    json body = {{"error", message}};
    if (!field.empty()) body["field"] = field;
    // jsonText replaces, not throws: a message may quote the client's invalid UTF-8.
    response.set_content(jsonText(body), "application/json");
}

constexpr const char* kRequestIdHeader = "X-Request-Id";

// A 500 tells the client only that it happened and which request it was; the
// reason, which may name internals, goes to the log under the same id.
// `doing` says what failed in the client's terms ("rendering", "GET /models").
void sendInternalError(httplib::Response& response, const std::string& requestId, std::string_view doing, std::string_view reason) {
    logError("request " + requestId + ": " + std::string(reason));
    response.status = 500;
    const json body = {{"error", "internal error while " + std::string(doing)},
                       {"request_id", requestId}};
    response.set_content(jsonText(body), "application/json");
}

// The route label for metrics: the known paths, and one bucket for the rest,
// so that a scan of random URLs cannot grow the metrics without bound.
std::string routeLabel(const std::string& path) {
    for (const char* known : {"/", "/render", "/models", "/healthz", "/metrics", "/openapi.json", "/app.js", "/style.css"})
        if (path == known) return path;
    return "other";
}

// Client bytes go into the log escaped, as nginx does: no terminal escapes, no forged lines.
std::string printable(std::string_view text) {
    std::string out;
    for (const unsigned char c : text) {
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            out += static_cast<char>(c);
        } else {
            char escaped[5];
            std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
            out += escaped;
        }
    }
    return out;
}

// nginx's "combined" format, one line per request.
std::string accessLogLine(const httplib::Request& request, const httplib::Response& response) {
    char stamp[40];
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(stamp, sizeof stamp, "%d/%b/%Y:%H:%M:%S +0000", &utc);
    std::ostringstream line;
    auto header = [&](const char* name) {
        const std::string v = request.get_header_value(name);
        return v.empty() ? std::string("-") : printable(v);
    };
    line << request.remote_addr << " - - [" << stamp << "] \"" << printable(request.method) << " " << printable(request.target) << " "
         << printable(request.version) << "\" " << response.status << " " << response.body.size() << " \"" << header("Referer")
         << "\" \"" << header("User-Agent") << "\"";
    return line.str();
}

// What caches may do with a /render frame (200, and the 304 that stands for
// it). A frame's bytes follow from its request alone (the ETag says which), so
// a GET, whose URL is the whole request, may be reused for --cache-max-age:
// by shared caches too, unless a token guards /render (a shared cache would
// hand the frame to clients without one). 0 keeps it but asks again each time
// (If-None-Match). A POST's request is its body, which HTTP caches do not key
// on: "no-cache" (nginx can key on the body: docs/nginx-replicas.conf).
std::string renderCacheControl(const std::string& method, int maxAgeSeconds, bool tokenGuarded) {
    if (method != "GET" || maxAgeSeconds <= 0) return "no-cache";
    return std::string(tokenGuarded ? "private" : "public") + ", max-age=" + std::to_string(maxAgeSeconds);
}

std::string antialiasingHeader(const AntialiasingChoice& drawn) {
    if (const std::string_view name = antialiasingName(drawn); !name.empty()) return std::string(name);
    // A sample count the request names cannot have (8 from a GPU asked for 4).
    return "msaa" + std::to_string(drawn.msaaSamples) + (drawn.method == Antialiasing::MsaaShader ? "-shader" : "");
}

// Only where the frame waited for them: `load`, reading a stored model's baked file
// (`loadMs`), and `upload`, its upload to the worker's GPU (in the draw, not counted in render).
std::string serverTiming(double queueMs, double loadMs, const RenderedFrame& frame, double encodeMs) {
    char text[280];
    char loadText[80] = "";
    if (loadMs > 0.0 && frame.uploadMs > 0.0)
        std::snprintf(loadText, sizeof loadText, "load;dur=%.3f, upload;dur=%.3f, ", loadMs, frame.uploadMs);
    else if (loadMs > 0.0)
        std::snprintf(loadText, sizeof loadText, "load;dur=%.3f, ", loadMs);
    else if (frame.uploadMs > 0.0)
        std::snprintf(loadText, sizeof loadText, "upload;dur=%.3f, ", frame.uploadMs);
    std::snprintf(text, sizeof text, "%squeue;dur=%.3f, render;dur=%.3f, resolve;dur=%.3f, readback;dur=%.3f, encode;dur=%.3f",
                  loadText, queueMs, frame.drawMs - frame.uploadMs, frame.resolveMs, frame.readbackMs, encodeMs);
    return text;
}

// X-LOD: what the frame drew, "levels=0:2,3:40; triangles=9120; full=121496; culled=73; error=0.84"
// (primitives per level of detail, triangles submitted, triangles at full detail, primitives
// outside the frustum, the largest projected error drawn in pixels; "clusters=K" where K
// clusters were culled (out of view or facing away); "mapped=N" where N primitives drew
// their level's normal map; with gpaa the edge lines drawn). The same request says the same.
std::string lodHeader(const DrawStats& draw) {
    std::string out = "levels=";
    bool first = true;
    for (std::size_t level = 0; level < draw.levels.size(); ++level) {
        if (draw.levels[level] == 0) continue;
        if (!first) out += ',';
        first = false;
        out += std::to_string(level);
        out += ':';
        out += std::to_string(draw.levels[level]);
    }
    char rest[160];
    std::snprintf(rest, sizeof rest, "; triangles=%zu; full=%zu; culled=%d; error=%.3f", draw.triangles, draw.fullTriangles,
                  draw.primitivesCulled, draw.maxProjectedError);
    out += rest;
    if (draw.clustersCulled > 0) out += "; clusters=" + std::to_string(draw.clustersCulled);
    if (draw.normalMapped > 0) out += "; mapped=" + std::to_string(draw.normalMapped);
    if (draw.edgeLinesOverflowed) out += "; edges=too many, not drawn";  // gpaa's cap: EdgeLines::maxLines
    else if (draw.edgePass) out += "; edges=" + std::to_string(draw.edgeLines);  // gpaa's lines
    return out;
}

// The streamed request this thread answers (POST /models), set around its routing.
thread_local const EdgeRequest* t_streamed = nullptr;

struct UploadBodyScope {
    explicit UploadBodyScope(const EdgeRequest& request) { t_streamed = request.bodyFile ? &request : nullptr; }
    ~UploadBodyScope() { t_streamed = nullptr; }
};

std::string pathOf(const std::string& target) { return target.substr(0, target.find('?')); }

}  // namespace

HttpService::HttpService(const ServeCommand& options, ModelRegistry& registry, ModelUploads* uploads, RenderPool& pool)
    : options_(options),
      rendererIdentity_(pool.glRenderer() + " " + pool.glVersion()),
      registry_(registry),
      uploads_(uploads),
      pool_(pool),
      encodeGate_(options.heavyEncodes, options.heavyEncodeMs),
      requestIdPrefix_(std::random_device{}()),
      server_(std::make_unique<RouterServer>()) {
    openApiJson();  // converted once, now: a broken embedded contract fails the start, not a request
    EdgeLimits limits;
    limits.maxConnections = static_cast<std::size_t>(options_.maxConnections);
    limits.idleTimeout = std::chrono::seconds(options_.keepAliveSeconds);
    limits.headTimeout = limits.bodyTimeout = std::chrono::milliseconds(options_.readTimeoutMs);
    limits.minBytesPerSecond = static_cast<std::size_t>(options_.minClientKiBPerSecond) * 1024;
    limits.maxBody = kMaxRenderBodyBytes;
    // A handler thread holds a request from its read to its answer (a render
    // waits for its worker there): enough for a full queue and every worker,
    // plus the cheap routes beside them. Idle and slow clients hold none.
    limits.handlerThreads = options_.httpThreads > 0 ? options_.httpThreads : options_.queue + options_.workers + 16;
    server_->set_payload_max_length(limits.maxBody);  // the edge has bounded the body already
    // Only for the Keep-Alive header cpp-httplib writes: the edge enforces both.
    server_->set_keep_alive_timeout(options_.keepAliveSeconds);
    server_->set_keep_alive_max_count(limits.maxRequestsPerConnection);
    EdgeEvents events;
    events.refused = [this](const WireRefusal& refusal) {
        metrics_.countRequest("other", refusal.status);
        metrics_.countConnectionClosed(edgeCloseName(EdgeClose::Refused));
        logWarning("refused on the wire (" + std::to_string(refusal.status) + "): " + refusal.error);
    };
    events.closed = [this](EdgeClose reason) {
        metrics_.countConnectionClosed(edgeCloseName(reason));
        if (reason == EdgeClose::HeadTimeout || reason == EdgeClose::BodyTimeout || reason == EdgeClose::WriteTimeout)
            logWarning(std::string("closed a connection: ") + edgeCloseName(reason));
    };
    limits.bodyRoute = [this](const RequestHead& head) { return routeBody(head); };
    edge_ = std::make_unique<ConnectionLoop>(
        limits,
        [this](EdgeRequest& request) {
            // cpp-httplib's request carries no file: the upload route finds
            // its body here, on the thread that answers it.
            const UploadBodyScope scope(request);
            return server_->answer(request);
        },
        events);
    installRoutes();
}

HttpService::~HttpService() = default;

int HttpService::bind() {
    const int port = edge_->bind(options_.host, options_.port);
    const EdgeLimits& limits = edge_->limits();
    logInfo("edge: at most " + std::to_string(limits.maxConnections) + " connections, " + std::to_string(limits.handlerThreads) +
            " handler threads; head within " + std::to_string(limits.headTimeout.count()) + " ms, body within " +
            std::to_string(limits.bodyTimeout.count()) + " ms, then at least " + std::to_string(limits.minBytesPerSecond / 1024) +
            " KiB/s (answers too), idle " + std::to_string(limits.idleTimeout.count() / 1000) + " s");
    return port;
}

void HttpService::serve() { edge_->run(); }

void HttpService::stop() {
    draining_.store(true);  // /healthz says so to whoever still asks on an open connection
    edge_->stop();
}

bool HttpService::listening() const { return edge_->running(); }

std::string HttpService::nextRequestId() {
    char text[32];
    std::snprintf(text, sizeof text, "%08x-%llu", requestIdPrefix_, static_cast<unsigned long long>(++requestCount_));
    return text;
}

bool HttpService::screen(const httplib::Request& request, httplib::Response& response) {
    response.set_header(kRequestIdHeader, nextRequestId());
    const std::string origin = request.get_header_value("Origin");
    const bool allowedOrigin = !options_.corsOrigin.empty() && origin == options_.corsOrigin;
    // With an origin configured, every answer depends on the request's Origin
    // (allowed or not): a cache must not give one origin's answer to another.
    if (!options_.corsOrigin.empty()) response.set_header("Vary", "Origin");
    if (allowedOrigin) {
        response.set_header("Access-Control-Allow-Origin", origin);
        response.set_header("Access-Control-Expose-Headers", "X-View, Server-Timing, ETag, X-Request-Id, X-LOD, X-Antialiasing");
    }
    if (request.method == "OPTIONS") {
        if (!allowedOrigin) {
            sendError(response, 403, "cross-origin requests are not allowed here (the server names none with --cors-origin)");
            return true;
        }
        response.status = 204;
        response.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE");
        response.set_header("Access-Control-Allow-Headers", "Content-Type, Authorization, If-None-Match");
        response.set_header("Access-Control-Max-Age", "600");
        return true;
    }
    // Everything but the page, its script and style, and /healthz (for load balancers): the model
    // list tells what the server holds, which is the token holder's to know.
    const bool guarded = request.path == "/render" || request.path == "/metrics" || request.path == "/models" ||
                         request.path.rfind("/models/", 0) == 0;
    if (guarded && !bearerAuthorized(request.get_header_value("Authorization"), options_.authToken)) {
        response.set_header("WWW-Authenticate", "Bearer realm=\"glserve\"");
        sendError(response, 401, "this server needs \"Authorization: Bearer <token>\" (its --auth-token) for " + request.path);
        return true;
    }
    return false;
}

void HttpService::installRoutes() {
    httplib::Server& s = *server_;
    s.set_pre_routing_handler([this](const httplib::Request& request, httplib::Response& response) {
        return screen(request, response) ? httplib::Server::HandlerResponse::Handled
                                         : httplib::Server::HandlerResponse::Unhandled;
    });
    auto page = [](std::string_view body, const char* type) {
        return [body, type](const httplib::Request&, httplib::Response& response) {
            response.set_content(std::string(body), type);
            response.set_header("Cache-Control", "no-cache");
        };
    };
    s.Get("/", page(web::index_html, "text/html; charset=utf-8"));
    s.Get("/app.js", page(web::app_js, "text/javascript; charset=utf-8"));
    s.Get("/style.css", page(web::style_css, "text/css; charset=utf-8"));
    s.Get("/healthz", [this](const httplib::Request&, httplib::Response& response) { handleHealth(response); });
    s.Get("/openapi.json", [](const httplib::Request&, httplib::Response& response) {
        response.set_content(openApiJson(), "application/json");
        response.set_header("Cache-Control", "no-cache");
    });
    s.Get("/models", [this](const httplib::Request&, httplib::Response& response) { handleModelList(response); });
    s.Post("/models", [this](const httplib::Request& request, httplib::Response& response) { handleUpload(request, response); });
    s.Get("/models/([^/]+)", [this](const httplib::Request& request, httplib::Response& response) { handleModel(request, response); });
    s.Delete("/models/([^/]+)", [this](const httplib::Request& request, httplib::Response& response) { handleModel(request, response); });
    s.Get("/metrics", [this](const httplib::Request&, httplib::Response& response) {
        response.set_content(metrics_.render(pool_.queueDepth(), pool_.capacity(), pool_.workers()),
                             "text/plain; version=0.0.4");
    });
    auto render = [this](const httplib::Request& request, httplib::Response& response) { handleRender(request, response); };
    s.Get("/render", render);
    s.Post("/render", render);

    // The wrong method on a known path is 405 with Allow, not 404.
    auto notAllowed = [](const char* allow) {
        return [allow](const httplib::Request& request, httplib::Response& response) {
            response.set_header("Allow", allow);
            sendError(response, 405, request.method + " is not allowed on " + request.path + " (allowed: " + allow + ")");
        };
    };
    s.Put("/models", notAllowed("GET, POST"));
    s.Delete("/models", notAllowed("GET, POST"));
    s.Patch("/models", notAllowed("GET, POST"));
    s.Post("/models/([^/]+)", notAllowed("GET, DELETE"));
    s.Put("/models/([^/]+)", notAllowed("GET, DELETE"));
    s.Patch("/models/([^/]+)", notAllowed("GET, DELETE"));
    for (const char* path : {"/", "/app.js", "/style.css", "/healthz", "/metrics", "/openapi.json"}) {
        s.Post(path, notAllowed("GET"));
        s.Put(path, notAllowed("GET"));
        s.Delete(path, notAllowed("GET"));
        s.Patch(path, notAllowed("GET"));
    }
    s.Put("/render", notAllowed("GET, POST"));
    s.Delete("/render", notAllowed("GET, POST"));
    s.Patch("/render", notAllowed("GET, POST"));

    s.set_error_handler([](const httplib::Request& request, httplib::Response& response) {
        if (!response.body.empty()) return;  // a handler already explained itself
        if (response.status == 404) sendError(response, 404, "no route " + request.path + " (try /, /render, /models, /healthz, /metrics, /openapi.json)");
        else if (response.status == 413) sendError(response, 413, "request body over the " + std::to_string(kMaxRenderBodyBytes / 1024) + " KiB limit");
        else sendError(response, response.status, "request refused (" + std::to_string(response.status) + ")");
    });
    s.set_exception_handler([this](const httplib::Request& request, httplib::Response& response, std::exception_ptr error) {
        std::string what = "unknown error";
        try {
            std::rethrow_exception(error);
        } catch (const std::exception& e) {
            what = e.what();
        } catch (...) {
        }
        std::string id = response.get_header_value(kRequestIdHeader);
        if (id.empty()) {
            id = nextRequestId();
            response.set_header(kRequestIdHeader, id);
        }
        sendInternalError(response, id, "answering " + printable(request.method) + " " + printable(request.path),
                          "unhandled exception on " + printable(request.method) + " " + printable(request.path) + ": " + what);
    });
    s.set_logger([this](const httplib::Request& request, const httplib::Response& response) {
        metrics_.countRequest(routeLabel(request.path), response.status);
        logLine("access", accessLogLine(request, response));
    });
}

void HttpService::handleHealth(httplib::Response& response) const {
    const int alive = pool_.aliveWorkers();
    const bool draining = draining_.load();
    const char* status = draining ? "draining" : alive == pool_.workers() ? "ok" : alive > 0 ? "degraded" : "down";
    // A load balancer's readiness check takes a replica out while it drains or has no worker.
    if (alive == 0 || draining) {
        response.status = 503;
        response.set_header("Retry-After", "5");
    }
    const json body = {{"status", status},
                       {"workers_alive", alive},
                       {"gl_renderer", pool_.glRenderer()},
                       {"gl_version", pool_.glVersion()},
                       {"render_version", std::string(kRenderVersion)},  // replicas that answer alike show the same
                       {"workers", pool_.workers()},
                       {"gl_displays", pool_.displaysInUse()},
                       {"queue_depth", pool_.queueDepth()},
                       {"queue_capacity", pool_.capacity()},
                       {"heavy_encodes", encodeGate_.heavyInUse()},
                       {"heavy_encode_slots", encodeGate_.heavySlots()}};
    response.set_content(jsonText(body), "application/json");
}

std::variant<std::monostate, StreamedBody, WireRefusal> HttpService::routeBody(const RequestHead& head) const {
    if (head.method != "POST" || pathOf(head.target) != "/models") return std::monostate{};
    if (!uploads_) return WireRefusal(404, "uploads are off on this server (it runs with --store none)");
    // A browser sends a cross-site form POST without asking (no preflight):
    // only this server's own page and the --cors-origin may upload from one.
    const auto origins = head.values("Origin");
    const auto hosts = head.values("Host");
    if (!origins.empty()) {
        const std::string origin(origins.front());
        const std::string host = hosts.empty() ? std::string() : std::string(hosts.front());
        const bool same = origin == "http://" + host || origin == "https://" + host;
        if (!same && (options_.corsOrigin.empty() || origin != options_.corsOrigin))
            return WireRefusal(403, "uploads from the page of " + quotedForError(origin) +
                                        " are not allowed here (this server's own page and --cors-origin may upload)");
    }
    const auto authorization = head.values("Authorization");
    if (!bearerAuthorized(authorization.empty() ? std::string_view() : authorization.front(), options_.authToken))
        return WireRefusal(401, "this server needs \"Authorization: Bearer <token>\" (its --auth-token) for /models",
                           "WWW-Authenticate: Bearer realm=\"glserve\"\r\n");
    const auto types = head.values("Content-Type");
    const std::string type = types.empty() ? std::string() : std::string(types.front());
    bool multipart = false;
    try {
        multipart = multipartBoundary(type).has_value();
    } catch (const MultipartError& e) {
        return WireRefusal(400, e.what());
    }
    const std::string media = type.substr(0, type.find(';'));
    if (!multipart && !extensionForContentType(type) && media != "application/octet-stream")
        return WireRefusal(415, "Content-Type \"" + quotedForError(type) +
                                    "\" is not a model type: send model/gltf-binary, model/gltf+json, model/obj, model/stl, "
                                    "model/x-ply, application/x-3ds, application/octet-stream with ?filename=, or "
                                    "multipart/form-data with the model and its files");
    try {
        return StreamedBody{std::make_shared<BodyFile>(uploads_->temporaryBodyPath()), options_.maxUploadBytes};
    } catch (const std::exception& e) {
        logError(std::string("upload: cannot create its file: ") + e.what());
        return WireRefusal(507, "the server cannot store an upload now (its store cannot be written)");
    }
}

void HttpService::handleModelList(httplib::Response& response) const {
    nlohmann::json listing = registry_.catalog().listing();
    if (const ModelStore* store = registry_.store())
        for (const StoredModel& stored : store->list()) listing["models"].push_back(ModelUploads::entryOf(stored));
    response.set_content(jsonText(listing), "application/json");
}

void HttpService::handleUpload(const httplib::Request& request, httplib::Response& response) {
    if (!uploads_) return sendError(response, 404, "uploads are off on this server (it runs with --store none)");
    // The edge streams a body to the store for the path /models as sent; another
    // spelling of it that the router decodes to /models (/%6Dodels) was read into memory.
    if (!t_streamed) return sendError(response, 400, "send uploads to /models, spelled so (the path was " + printable(request.target) + ")");
    const auto types = t_streamed->head.values("Content-Type");
    // Whatever the answer, the body's file is gone before it is written.
    struct Discard {
        BodyFile& file;
        ~Discard() { file.discard(); }
    } discard{*t_streamed->bodyFile};
    for (const auto& [name, value] : request.params)
        if (name != "filename" && name != "name")
            return sendError(response, 400, "POST /models takes ?filename= and ?name=, not ?" + printable(name), name);
    const std::string label = request.get_param_value("name");
    if (label.size() > 256) return sendError(response, 400, "name is longer than 256 bytes", "name");
    UploadAnswer answer;
    try {
        answer = uploads_->upload(*t_streamed->bodyFile, types.empty() ? std::string_view() : types.front(),
                                  request.get_param_value("filename"), label);
    } catch (const StoreError& e) {
        if (e.errorNumber == ENOSPC || e.errorNumber == EDQUOT) return sendError(response, 507, "the store's disk is full");
        return sendInternalError(response, response.get_header_value(kRequestIdHeader), "storing the upload", e.what());
    }
    if (answer.status == 503) response.set_header("Retry-After", "2");
    if (answer.status != 200 && answer.status != 201) return sendError(response, answer.status, answer.error);
    response.status = answer.status;
    response.set_header("Location", "/models/" + answer.id);
    response.set_content(jsonText(answer.entry), "application/json");
}

void HttpService::handleModel(const httplib::Request& request, httplib::Response& response) {
    const std::string key = request.matches.size() > 1 ? std::string(request.matches[1]) : std::string();
    if (const auto index = registry_.catalog().find(key)) {
        if (request.method == "DELETE") {
            response.set_header("Allow", "GET");
            return sendError(response, 405, "\"" + key + "\" is " + (*index == 0 ? "the built-in house" : "a --models entry") +
                                                 ": only uploaded models can be deleted");
        }
        const auto& entry = registry_.catalog().entries()[static_cast<std::size_t>(*index)];
        return response.set_content(jsonText(modelEntryJson(entry->name, entry->model)), "application/json");
    }
    const ModelStore* store = registry_.store();
    const auto stored = store ? store->find(key) : std::nullopt;
    if (!stored) return sendError(response, 404, "no model \"" + printable(key) + "\" (GET /models lists the names and ids)");
    if (request.method == "DELETE") {
        const bool removed = store->remove(key);
        registry_.forget(key);
        if (!removed) return sendError(response, 404, "no model \"" + printable(key) + "\" (deleted meanwhile)");
        logInfo("model " + key + " deleted");
        response.status = 204;
        return;
    }
    response.set_content(jsonText(ModelUploads::entryOf(*stored)), "application/json");
}

void HttpService::handleRender(const httplib::Request& request, httplib::Response& response) {
    const auto start = Clock::now();
    RenderRequest parsed;
    try {
        if (request.method == "POST") {
            // The body is JSON whatever Content-Type says (curl -d sends a form type).
            // The query may name the model, and nothing else: a load balancer
            // routes by it (nginx's `hash $arg_model`) without reading the body.
            for (const auto& [name, value] : request.params)
                if (name != "model")
                    throw RequestError("POST /render takes its fields in the JSON body; the query may hold model alone, not " +
                                           printable(name),
                                       name);
            parsed = parseRenderRequest(request.body, options_.policy);
            if (request.has_param("model")) {
                const std::string queried = request.get_param_value("model");
                if (parsed.modelGiven && parsed.model != queried)
                    throw RequestError("the query's model \"" + printable(queried) + "\" is not the body's \"" + printable(parsed.model) +
                                           "\"",
                                       "model");
                if (queried.empty() || queried.size() > 512) throw RequestError("model must be 1 to 512 bytes", "model");
                parsed.model = queried;
            }
        } else {
            parsed = renderRequestFromJson(jsonFromQuery(request.params), options_.policy);
        }
    } catch (const RequestError& e) {
        return sendError(response, 400, e.what(), e.field);
    }

    const auto deadline = start + std::chrono::milliseconds(options_.deadlineMs);
    std::optional<ModelRegistry::Found> found;
    try {
        found = registry_.find(parsed.model, deadline);
    } catch (const ModelRegistry::LoadTimeout& e) {
        response.set_header("Retry-After", "1");
        return sendError(response, 503, e.what());
    } catch (const ModelError& e) {
        return sendInternalError(response, response.get_header_value(kRequestIdHeader), "loading model " + printable(parsed.model), e.what());
    }
    if (!found)
        return sendError(response, 400, "unknown model \"" + parsed.model + "\"; GET /models lists the names and ids", "model");
    const int index = found->index;
    const Model& model = *found->model;
    const View view = resultingView(parsed, model);
    // Identical requests render identical bytes, so a client that holds this
    // frame is told so before anything is rendered.
    const std::string etag = frameETag(parsed, view, rendererIdentity_, model.contentHash);
    response.set_header("ETag", etag);
    response.set_header("X-View", viewToJson(view));
    // Only on the frame and its 304 (which carries what the 200 would): never on an error.
    const std::string cacheControl = renderCacheControl(request.method, options_.cacheMaxAgeSeconds, !options_.authToken.empty());
    if (ifNoneMatchHits(request.get_header_value("If-None-Match"), etag)) {
        response.status = 304;
        response.set_header("Cache-Control", cacheControl);
        return;
    }
    std::optional<EncodeGate::Ticket> encodeTicket = encodeGate_.admit(parsed);
    if (!encodeTicket) {
        response.set_header("Retry-After", "1");
        return sendError(response, 503,
                         "too many expensive encodes at once (" + std::to_string(encodeGate_.heavySlots()) +
                             " allowed; this one is estimated at " + std::to_string(int(estimatedEncodeMs(parsed))) +
                             " ms: a lower png level, no \"all\" filter or fewer pixels is cheaper); retry shortly");
    }
    FrameSpec frame = frameSpecFor(parsed, view, model, index);
    frame.stored = found->stored;
    auto future = pool_.submit(frame, deadline);
    if (!future) {
        response.set_header("Retry-After", "1");
        return sendError(response, 503, "render queue full (" + std::to_string(pool_.capacity()) + " waiting); retry shortly");
    }
    RenderOutcome outcome = future->get();
    switch (outcome.status) {
        case RenderOutcome::Status::Rendered: break;
        case RenderOutcome::Status::Expired:
            response.set_header("Retry-After", "1");
            return sendError(response, 503, outcome.error);
        case RenderOutcome::Status::Invalid: return sendError(response, 400, outcome.error, outcome.field);
        case RenderOutcome::Status::Failed:
            return sendInternalError(response, response.get_header_value(kRequestIdHeader), "rendering", outcome.error);
        case RenderOutcome::Status::Unavailable:
            response.set_header("Retry-After", "5");  // a worker is being rebuilt, or none is left
            return sendError(response, 503, outcome.error);
    }

    // Encoding runs here, on the HTTP thread: the GL worker is already drawing the next frame.
    const auto encodeStart = Clock::now();
    EncodedFrame encoded = encodeFrame(outcome.frame.image, parsed);
    const double encodeMs = millisecondsSince(encodeStart);
    pool_.recycle(std::move(outcome.frame.image));

    metrics_.observe(Metrics::Stage::Queue, outcome.queueMs);
    metrics_.observe(Metrics::Stage::Render, outcome.frame.drawMs);
    metrics_.observe(Metrics::Stage::Resolve, outcome.frame.resolveMs);
    metrics_.observe(Metrics::Stage::Readback, outcome.frame.readbackMs);
    metrics_.observe(Metrics::Stage::Encode, encodeMs);
    metrics_.observe(Metrics::Stage::Total, millisecondsSince(start));
    metrics_.countFrame();
    metrics_.countDraw(outcome.frame.draw.triangles, outcome.frame.draw.primitivesCulled, outcome.frame.draw.levels);

    response.set_header("Server-Timing", serverTiming(outcome.queueMs, found->loadMs, outcome.frame, encodeMs));
    response.set_header("X-LOD", lodHeader(outcome.frame.draw));
    // What the frame was anti-aliased with: "auto" resolved (gpaa, ssaa2 or msaa4, per frame),
    // and MSAA by the samples GL allocated (msaa2 is drawn with 4 on llvmpipe).
    response.set_header("X-Antialiasing", antialiasingHeader(outcome.frame.antialiasing));
    response.set_header("Cache-Control", cacheControl);
    response.set_content(std::move(encoded.bytes), std::string(encoded.contentType));
}

}  // namespace glserve
