// The server's answers checked against docs/openapi.yaml by a validating proxy that shares no code
// with it: @stoplight/prism-cli's `proxy --errors` (tests/contract), started in front of a real
// server. Every route, each kind of answer (frames, JSON, 304, errors) goes through it; a request
// or an answer that breaks the document comes back as prism's own problem instead of the server's.
// prism re-encodes binary bodies on the way back (stoplightio/prism#2349), so frames are checked
// by status and headers here and decoded by the other suites, which talk to the server directly.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

const std::string kPrism = std::string(GLSERVE_SOURCE_DIR) + "/tests/contract/node_modules/.bin/prism";
const std::string kDocument = std::string(GLSERVE_SOURCE_DIR) + "/docs/openapi.yaml";


class ContractProxyTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        ASSERT_TRUE(std::filesystem::exists(kPrism)) << kPrism << " is missing: scripts/setup.sh --with-browser installs it";
        // A store of its own: the uploads below must not show in another suite's catalog.
        storePath_ = std::string(GLSERVE_TEST_OUTPUT_DIR) + "/contract-store-" + std::to_string(::getpid());
        std::filesystem::remove_all(storePath_);
        server_ = new ServerProcess({"--store", storePath_});
        port_ = testing::freeLoopbackPort();
        logPath_ = std::string(GLSERVE_TEST_OUTPUT_DIR) + "/prism-" + std::to_string(::getpid()) + ".log";
        pid_ = testing::spawnProcess({kPrism, "proxy", kDocument, "http://127.0.0.1:" + std::to_string(server_->port()),
                                      "--errors", "--host", "127.0.0.1", "--port", std::to_string(port_)},
                                     {}, logPath_);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (std::chrono::steady_clock::now() < deadline) {
            httplib::Client probe("127.0.0.1", port_);
            probe.set_connection_timeout(0, 200000);
            if (probe.Get("/healthz")) return;  // any answer: prism is up (a violation is the tests' to report)
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        FAIL() << "prism did not answer within 60 s:\n" << prismLog();
    }
    static void TearDownTestSuite() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            ::waitpid(pid_, nullptr, 0);
            pid_ = -1;
        }
        if (server_) {
            EXPECT_EQ(server_->terminate(), 0) << server_->log();
        }
        delete server_;
        server_ = nullptr;
        std::filesystem::remove_all(storePath_);
    }
    static std::string prismLog() {
        std::ifstream in(logPath_);
        std::stringstream text;
        text << in.rdbuf();
        return text.str();
    }
    static httplib::Client proxy() {
        httplib::Client c("127.0.0.1", port_);
        c.set_read_timeout(30, 0);
        return c;
    }
    // The answer came from the server and the proxy found it and its request as documented.
    static void expectConforming(const httplib::Result& res, int status, const std::string& what) {
        ASSERT_TRUE(res) << what;
        EXPECT_EQ(res->status, status) << what << ": " << res->body.substr(0, 600);
        EXPECT_FALSE(res->has_header("sl-violations")) << what << ": " << res->get_header_value("sl-violations");
        EXPECT_NE(res->get_header_value("Content-Type"), "application/problem+json") << what << ": " << res->body.substr(0, 600);
    }
    static inline ServerProcess* server_ = nullptr;
    static inline int pid_ = -1, port_ = 0;
    static inline std::string logPath_, storePath_;
};

TEST_F(ContractProxyTest, EveryRouteAnswersAsDocumented) {
    for (const char* path : {"/", "/app.js", "/style.css", "/healthz", "/models", "/metrics", "/openapi.json"})
        expectConforming(proxy().Get(path), 200, path);
}

TEST_F(ContractProxyTest, UploadsAndTheirRoutesAnswerAsDocumented) {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const auto created = proxy().Post("/models?name=tetrahedron", obj, "model/obj");
    expectConforming(created, 201, "POST /models");
    ASSERT_TRUE(created && created->status == 201);
    const std::string id = json::parse(created->body).at("id");
    expectConforming(proxy().Post("/models?name=tetrahedron", obj, "model/obj"), 200, "the same upload again");
    const std::string boundary = "contractBoundary";
    const std::string form = "--" + boundary + "\r\nContent-Disposition: form-data; name=\"file\"; filename=\"t.obj\"\r\nContent-Type: application/octet-stream\r\n\r\n" + obj +
                             "\r\n--" + boundary + "--\r\n";
    expectConforming(proxy().Post("/models", form, "multipart/form-data; boundary=" + boundary), 201, "a multipart upload");
    expectConforming(proxy().Get("/models"), 200, "GET /models with uploads");
    expectConforming(proxy().Get("/models/" + id), 200, "GET /models/{id}");
    expectConforming(proxy().Get("/render?width=32&height=32&model=" + id), 200, "a frame of the upload");
    // A type the document does not list: the proxy refuses it (422), the server too (415).
    const auto html = proxy().Post("/models", "<html>", "text/html");
    ASSERT_TRUE(html);
    EXPECT_EQ(html->status, 422);
    EXPECT_EQ(server_->client().Post("/models", "<html>", "text/html")->status, 415);
    expectConforming(proxy().Post("/models?filename=x.obj", "v 0 0 0\n", "application/octet-stream"), 422, "a model with no faces");
    expectConforming(proxy().Delete("/models/house"), 405, "DELETE of the house");
    expectConforming(proxy().Delete("/models/" + id), 204, "DELETE /models/{id}");
    expectConforming(proxy().Get("/models/" + id), 404, "GET of a deleted model");
}

TEST_F(ContractProxyTest, FramesByQueryAndBodyAndTheirRevalidationAnswerAsDocumented) {
    for (const char* target : {"/render?width=64&height=48", "/render?width=64&height=64&format=jpeg&quality=80",
                               "/render?width=32&height=32&model=house&texture=wood&aa=gpaa&shading=gouraud",
                               "/render?width=32&height=32&view.yaw=30&view.pitch=15&light.position=1,2,3&png.level=1"})
        expectConforming(proxy().Get(target), 200, target);
    const json body = {{"width", 64}, {"height", 48}, {"rotate", {{"dx", 40}, {"dy", -20}}}, {"material", {{"shininess", 8}}},
                       {"background", {0.2, 0.3, 0.4}}};
    const auto posted = proxy().Post("/render", body.dump(), "application/json");
    expectConforming(posted, 200, "POST /render");
    ASSERT_TRUE(posted && posted->has_header("ETag"));
    const auto first = proxy().Get("/render?width=40&height=40");
    ASSERT_TRUE(first && first->has_header("ETag"));
    const auto again = proxy().Get("/render?width=40&height=40", {{"If-None-Match", first->get_header_value("ETag")}});
    expectConforming(again, 304, "GET /render with If-None-Match");
}

TEST_F(ContractProxyTest, TheServersRefusalsAnswerAsDocumented) {
    // Requests the document allows that the server refuses (a name it lacks, fields that exclude
    // each other, a field it does not know): the server's 400 must be the documented Error.
    expectConforming(proxy().Get("/render?model=no-such-model"), 400, "an unknown model");
    expectConforming(proxy().Post("/render", R"({"lod": {"level": 1, "max_pixel_error": 2}})", "application/json"), 400,
                     "level and max_pixel_error together");
    expectConforming(proxy().Get("/render?no_such_field=1"), 400, "an unknown query field");
}

TEST_F(ContractProxyTest, WhatTheDocumentForbidsTheServerRefusesToo) {
    // The proxy answers 422 for a request the document rules out; the server, asked directly, 400.
    const auto check = [](const std::string& what, const httplib::Result& viaProxy, const httplib::Result& direct) {
        ASSERT_TRUE(viaProxy && direct) << what;
        EXPECT_EQ(viaProxy->status, 422) << what << ": " << viaProxy->body.substr(0, 400);
        EXPECT_EQ(direct->status, 400) << what << ": " << direct->body.substr(0, 400);
    };
    check("width past its maximum", proxy().Get("/render?width=99999"), server_->client().Get("/render?width=99999"));
    const std::string unknown = R"({"width": 64, "no_such_field": 1})";
    check("an unknown body field", proxy().Post("/render", unknown, "application/json"),
          server_->client().Post("/render", unknown, "application/json"));
    const std::string wrongType = R"({"view": {"yaw": "thirty"}})";
    check("a string for a number", proxy().Post("/render", wrongType, "application/json"),
          server_->client().Post("/render", wrongType, "application/json"));
}

}  // namespace
}  // namespace glserve
