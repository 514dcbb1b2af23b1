// The contract the server serves (GET /openapi.json, docs/openapi.yaml) against the server itself:
// every route it lists answers, every route the server has is listed, and the request's fields
// are the ones the server accepts, object by object, as its own "unknown field" answers name them.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

class ContractTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        server_ = new ServerProcess();
        const auto res = server_->client().Get("/openapi.json");
        ASSERT_TRUE(res && res->status == 200);
        ASSERT_EQ(res->get_header_value("Content-Type"), "application/json");
        document_ = json::parse(res->body);
    }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    // The object schema at `ref` ("#/components/schemas/View"), its $refs followed.
    static const json& schema(const json& node) {
        if (!node.contains("$ref")) return node;
        const std::string ref = node.at("$ref");
        return document_.at("components").at("schemas").at(ref.substr(ref.rfind('/') + 1));
    }
    // The fields the server accepts in the object at `prefix` ("" for the request, "view."
    // for view), as its 400 for an unknown one there lists them.
    static std::set<std::string> acceptedFields(const std::string& prefix) {
        json body = {{"no_such_field", 1}};
        if (!prefix.empty()) body = {{prefix.substr(0, prefix.size() - 1), body}};
        const auto res = server_->client().Post("/render", body.dump(), "application/json");
        EXPECT_TRUE(res && res->status == 400);
        const std::string error = res ? json::parse(res->body).value("error", "") : "";
        const std::size_t open = error.find("(known here: "), close = error.rfind(')');
        EXPECT_NE(open, std::string::npos) << error;
        std::set<std::string> fields;
        std::stringstream list(error.substr(open + 13, close - open - 13));
        for (std::string field; std::getline(list >> std::ws, field, ',');) fields.insert(field);
        return fields;
    }
    static std::set<std::string> documentedFields(const json& object) {
        std::set<std::string> fields;
        for (const auto& [name, _] : schema(object).at("properties").items()) fields.insert(name);
        return fields;
    }
    static inline ServerProcess* server_ = nullptr;
    static inline json document_;
};

TEST_F(ContractTest, TheDocumentIsOpenApi31AndListsEveryRoute) {
    EXPECT_EQ(document_.at("openapi"), "3.1.0");
    std::set<std::string> paths;
    for (const auto& [path, _] : document_.at("paths").items()) paths.insert(path);
    EXPECT_EQ(paths, (std::set<std::string>{"/", "/app.js", "/style.css", "/render", "/models", "/models/{id}", "/healthz", "/metrics",
                                            "/openapi.json"}));
    for (std::string path : paths) {
        if (const auto at = path.find("{id}"); at != std::string::npos) path.replace(at, 4, "house");
        const auto res = server_->client().Get(path);
        ASSERT_TRUE(res) << path;
        EXPECT_EQ(res->status, 200) << path << " is in the document but does not answer";
    }
    // A route the server has and the document lacks would answer here; an unknown one is 404.
    EXPECT_EQ(server_->client().Get("/no-such-route")->status, 404);
}

TEST_F(ContractTest, TheRequestsFieldsAreTheOnesTheServerAccepts) {
    const json& request = document_.at("components").at("schemas").at("RenderRequest");
    EXPECT_EQ(documentedFields(request), acceptedFields("")) << "the request's top-level fields";
    EXPECT_EQ(request.value("additionalProperties", true), false) << "an unknown field is an error, as the server says";
    for (const char* object : {"view", "rotate", "pan", "light", "material", "lod", "png"}) {
        SCOPED_TRACE(object);
        EXPECT_EQ(documentedFields(request.at("properties").at(object)), acceptedFields(std::string(object) + "."));
    }
}

TEST_F(ContractTest, TheGetParametersAreTheBodysFieldsFlattened) {
    std::set<std::string> parameters, flattened;
    for (const auto& p : document_.at("paths").at("/render").at("get").at("parameters"))
        if (p.contains("name") && p.at("in") == "query") parameters.insert(p.at("name"));
    const json& request = document_.at("components").at("schemas").at("RenderRequest");
    for (const auto& [name, property] : request.at("properties").items()) {
        const json& s = schema(property);
        if (s.value("type", "") == "object" && s.contains("properties")) {
            for (const auto& [inner, _] : s.at("properties").items()) flattened.insert(name + "." + inner);
        } else {
            flattened.insert(name);
        }
    }
    EXPECT_EQ(parameters, flattened);
}

}  // namespace
}  // namespace glserve
