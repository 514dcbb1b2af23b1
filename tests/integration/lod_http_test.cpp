// Level of detail over HTTP: the lod fields, their 400s, the X-LOD header, /metrics, and the ETag that holds them.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

class HttpLodTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { server_ = new ServerProcess({"--models", "/usr/share/glmark2/models/bunny.obj"}); }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    static httplib::Result post(const json& extra) {
        json body = {{"model", "bunny"}, {"width", 256}, {"height", 256}, {"msaa", 0}};
        body.update(extra);
        return server_->client().Post("/render", body.dump(), "application/json");
    }
    // "levels=0:1; triangles=69666; ..." -> triangles
    static long triangles(const httplib::Result& r) {
        std::smatch m;
        const std::string header = r->get_header_value("X-LOD");
        if (!std::regex_search(header, m, std::regex("triangles=([0-9]+)"))) return -1;
        return std::stol(m[1]);
    }
    static inline ServerProcess* server_ = nullptr;
};

TEST_F(HttpLodTest, XLodSaysTheLevelsAndTriangles) {
    auto full = post({{"lod", {{"level", 0}}}});
    ASSERT_TRUE(full);
    ASSERT_EQ(full->status, 200) << full->body;
    // The bunny's back, away from the default view: 143 of its 545 clusters
    // (runs of 128 along a Morton curve, model/clusters.h) face away, unsent.
    EXPECT_EQ(full->get_header_value("X-LOD"), "levels=0:1; triangles=51362; full=69666; culled=0; error=0.000; clusters=143");
    auto automatic = post(json::object());
    ASSERT_TRUE(automatic);
    const std::string header = automatic->get_header_value("X-LOD");
    EXPECT_TRUE(std::regex_match(header, std::regex("levels=[1-9][0-9]*:1; triangles=[0-9]+; full=69666; culled=0; error=[01]\\.[0-9]{3}(; clusters=[0-9]+)?; mapped=1")))
        << header;
    EXPECT_LT(triangles(automatic), 69666 / 2);
    auto coarse = post({{"lod", {{"max_pixel_error", 8}}}});
    ASSERT_TRUE(coarse);
    EXPECT_LT(triangles(coarse), triangles(automatic));
    // The house: one primitive, 14 triangles; anti-aliased by default with
    // gpaa, whose lines are counted (its 15 seams: the house is drawn two-sided,
    // so every one shows; the quads' diagonals are smooth).
    auto house = server_->client().Post("/render", R"({"width": 64, "height": 64})", "application/json");
    ASSERT_TRUE(house);
    EXPECT_EQ(house->get_header_value("X-LOD"), "levels=0:1; triangles=14; full=14; culled=0; error=0.000; edges=15");
    // The page may read it across origins.
    auto metrics = server_->client().Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_NE(metrics->body.find("glserve_triangles_drawn_total "), std::string::npos);
    EXPECT_NE(metrics->body.find("glserve_lod_primitives_total{level=\"0\"} "), std::string::npos) << metrics->body;
    EXPECT_NE(metrics->body.find("glserve_primitives_culled_total "), std::string::npos);
}

TEST_F(HttpLodTest, LodFieldsAreInTheETagAndGiveTheSameBytes) {
    auto a = post({{"lod", {{"max_pixel_error", 2}}}}), b = post({{"lod", {{"max_pixel_error", 2}}}});
    auto c = post({{"lod", {{"max_pixel_error", 3}}}}), d = post({{"lod", {{"level", 2}}}}), e = post(json::object());
    ASSERT_TRUE(a && b && c && d && e);
    EXPECT_EQ(a->body, b->body);
    EXPECT_EQ(a->get_header_value("ETag"), b->get_header_value("ETag"));
    EXPECT_EQ(a->get_header_value("X-LOD"), b->get_header_value("X-LOD"));
    const std::set<std::string> tags = {a->get_header_value("ETag"), c->get_header_value("ETag"),
                                        d->get_header_value("ETag"), e->get_header_value("ETag")};
    EXPECT_EQ(tags.size(), 4u);
    // The default written out is the default.
    auto one = post({{"lod", {{"max_pixel_error", 1}}}});
    ASSERT_TRUE(one);
    EXPECT_EQ(one->get_header_value("ETag"), e->get_header_value("ETag"));
    EXPECT_EQ(one->body, e->body);
    // The query form.
    auto q = server_->client().Get("/render?model=bunny&width=256&height=256&msaa=0&lod.level=2");
    ASSERT_TRUE(q);
    EXPECT_EQ(q->status, 200);
    EXPECT_EQ(q->body, d->body);
}

TEST_F(HttpLodTest, BadLodValuesAre400NamingTheField) {
    const std::vector<std::pair<json, std::string>> cases = {
        {{{"lod", {{"max_pixel_error", -1}}}}, "lod.max_pixel_error"},
        {{{"lod", {{"max_pixel_error", "big"}}}}, "lod.max_pixel_error"},
        {{{"lod", {{"max_pixel_error", 1e7}}}}, "lod.max_pixel_error"},
        {{{"lod", {{"level", -1}}}}, "lod.level"},
        {{{"lod", {{"level", 1.5}}}}, "lod.level"},
        {{{"lod", {{"level", 65}}}}, "lod.level"},
        {{{"lod", {{"level", 1}, {"max_pixel_error", 2}}}}, "lod.level"},
        {{{"lod", {{"levle", 1}}}}, "lod.levle"},
        {{{"lod", 3}}, "lod"},
    };
    for (const auto& [body, field] : cases) {
        auto r = post(body);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << body.dump();
        EXPECT_EQ(json::parse(r->body).value("field", ""), field) << body.dump() << " -> " << r->body;
    }
}

}  // namespace
}  // namespace glserve
