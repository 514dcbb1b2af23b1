#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "model/paper_mesh.h"
#include "server/api_json.h"
#include "server/render_request.h"

namespace glserve {
namespace {

constexpr const char* kDesignExample = R"({
  "width": 512, "height": 512,
  "view":     {"orientation": [1, 0, 0, 0], "distance": 8.0, "fov": 45,
               "offset": [0, 0]},
  "rotate":   {"dx": 12, "dy": -3},
  "pan":      {"dx": 0, "dy": 0},
  "zoom":     0.1,
  "light":    {"position": [0, 0, 2], "ambient": [0.2, 0.2, 0.2],
               "diffuse": [0.8, 0.8, 0.8], "specular": [1, 1, 1]},
  "material": {"ambient": [1, 1, 1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
               "shininess": 32},
  "texture":  "brick",
  "shading":  "phong",
  "msaa":     4,
  "background": [0.1, 0.1, 0.15],
  "png":      {"level": 1}
})";

RequestError expectError(const std::string& body, const RequestPolicy& policy = {}) {
    try {
        parseRenderRequest(body, policy);
    } catch (const RequestError& e) {
        return e;
    }
    ADD_FAILURE() << "accepted: " << body;
    return RequestError("", "");
}

TEST(ApiJson, AcceptsTheDesignExample) {
    const RenderRequest r = parseRenderRequest(kDesignExample, {});
    EXPECT_EQ(r.width, 512);
    EXPECT_EQ(r.change.rotateDx, 12);
    EXPECT_EQ(r.change.rotateDy, -3);
    EXPECT_DOUBLE_EQ(r.change.zoom, 0.1);
    EXPECT_EQ(r.texture, TextureName::Brick);
    EXPECT_EQ(r.shading, Shading::Phong);
    EXPECT_EQ(r.msaa, 4);
    EXPECT_EQ(r.png.level, 1);
    EXPECT_EQ(r.material.shininess, 32);
}

TEST(ApiJson, EmptyBodyMeansAllDefaults) {
    const RenderRequest r = parseRenderRequest("", {});
    EXPECT_EQ(r.width, 512);
    EXPECT_EQ(r.view.distance, 8.0);
    EXPECT_EQ(r.texture, TextureName::Brick);
}

TEST(ApiJson, RejectsEachClassOfBadFieldByName) {
    struct Case {
        const char* body;
        const char* field;
        const char* words;
    };
    const Case cases[] = {
        {R"({"widht": 5})", "widht", "unknown field"},
        {R"({"light": {"colour": [1,1,1]}})", "light.colour", "unknown field"},
        {R"({"width": "512"})", "width", "must be a number"},
        {R"({"width": 512.5})", "width", "whole number"},
        {R"({"width": 0})", "width", "out of range"},
        {R"({"width": 5000})", "width", "out of range"},
        {R"({"height": -1})", "height", "out of range"},
        {R"({"light": {"position": [0, "x", 2]}})", "light.position[1]", "must be a number"},
        {R"({"light": {"position": [0, 2]}})", "light.position", "array of 3 numbers"},
        {R"({"light": {"diffuse": [-1, 0, 0]}})", "light.diffuse[0]", "out of range"},
        {R"({"material": {"shininess": -1}})", "material.shininess", "out of range"},
        {R"({"view": {"orientation": [0, 0, 0, 0]}})", "view.orientation", "zero quaternion"},
        {R"({"view": {"orientation": [1, 0, 0, 0], "yaw": 10}})", "view.orientation", "not both"},
        {R"({"view": {"fov": 0}})", "view.fov", "out of range"},
        {R"({"view": 3})", "view", "must be a JSON object"},
        {R"({"rotate": {"dx": "left"}})", "rotate.dx", "must be a number"},
        {R"({"texture": "../../etc/passwd"})", "texture", "brick, wood, none"},
        {R"({"shading": "flat"})", "shading", "phong, gouraud"},
        {R"({"msaa": 3})", "msaa", "0, 1, 2 or 4"},
        {R"({"background": [0, 0, 2]})", "background[2]", "out of range"},
        {R"({"png": {"level": 10}})", "png.level", "out of range"},
        {R"({"png": {"filter": "best"}})", "png.filter", "one of"},
        {R"({"zoom": null})", "zoom", "must be a number"},
    };
    for (const auto& c : cases) {
        const RequestError e = expectError(c.body);
        EXPECT_EQ(e.field, c.field) << c.body << " -> " << e.what();
        EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << c.body << " -> " << e.what();
    }
}

TEST(ApiJson, MalformedJsonHasNoField) {
    EXPECT_NE(std::string(expectError(R"({"zoom": 1e400})").what()).find("malformed JSON"), std::string::npos);
    const RequestError e = expectError(R"({"width": )");
    EXPECT_EQ(e.field, "");
    EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
    EXPECT_NE(std::string(expectError("[1, 2]").what()).find("must be a JSON object"), std::string::npos);
}

TEST(ApiJson, FrameOverThePixelLimitIsRejected) {
    RequestPolicy policy;
    policy.maxPixels = 1000;
    const RequestError e = expectError(R"({"width": 100, "height": 100})", policy);
    EXPECT_NE(std::string(e.what()).find("exceeds the limit of 1000 pixels"), std::string::npos);
}

TEST(ApiJson, QueryFormBuildsTheSameRequest) {
    const std::multimap<std::string, std::string> query = {
        {"width", "320"}, {"light.position", "1,2,3"}, {"view.yaw", "30"}, {"texture", "wood"}, {"zoom", "-0.1"}};
    const RenderRequest r = renderRequestFromJson(jsonFromQuery(query), {});
    EXPECT_EQ(r.width, 320);
    EXPECT_EQ(r.light.position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(r.texture, TextureName::Wood);
    EXPECT_DOUBLE_EQ(r.change.zoom, -0.1);
    EXPECT_NEAR(toYawPitchRoll(r.view.orientation).yaw, 30.0, 1e-12);
}

TEST(ApiJson, QueryErrorsNameTheField) {
    try {
        renderRequestFromJson(jsonFromQuery({{"light.position", "1,x,3"}}), {});
        FAIL();
    } catch (const RequestError& e) {
        EXPECT_EQ(e.field, "light.position[1]");
    }
    EXPECT_THROW(jsonFromQuery({{"light", "1"}, {"light.position", "1,2,3"}}), RequestError);
    EXPECT_THROW(jsonFromQuery({{"light..position", "1"}}), RequestError);
}

TEST(ApiJson, ViewRoundTripsThroughXViewJson) {
    View v;
    v.orientation = fromYawPitchRoll({12.5, -33.25, 7});
    v.distance = 6.3;
    v.offset = {0.25, -1.5};
    const std::string text = viewToJson(v);
    const RenderRequest r = parseRenderRequest(R"({"view": )" + text + "}", {});
    EXPECT_EQ(viewToJson(r.view), text);
}

}  // namespace
}  // namespace glserve

namespace glserve {
namespace {

TEST(ApiJsonModels, ModelTextureMaterialAndDistanceAreRecorded) {
    const RenderRequest plain = parseRenderRequest("{}", {});
    EXPECT_EQ(plain.model, "house");
    EXPECT_FALSE(plain.textureGiven || plain.textureFromModel || plain.materialGiven || plain.distanceGiven);
    const RenderRequest r = parseRenderRequest(
        R"({"model": "glTF2/box", "texture": "model", "material": {"shininess": 4}, "view": {"distance": 3}})", {});
    EXPECT_EQ(r.model, "glTF2/box");
    EXPECT_TRUE(r.textureGiven);
    EXPECT_TRUE(r.textureFromModel);
    EXPECT_TRUE(r.materialGiven);
    EXPECT_TRUE(r.distanceGiven);
    const RenderRequest wood = parseRenderRequest(R"({"texture": "wood", "view": {"yaw": 3}})", {});
    EXPECT_TRUE(wood.textureGiven);
    EXPECT_FALSE(wood.textureFromModel);
    EXPECT_EQ(wood.texture, TextureName::Wood);
    EXPECT_FALSE(wood.distanceGiven);
}

TEST(ApiJsonModels, AModelNameMustBeANonEmptyString) {
    for (const char* body : {R"({"model": 3})", R"({"model": ""})"}) {
        try {
            parseRenderRequest(body, {});
            ADD_FAILURE() << body;
        } catch (const RequestError& e) {
            EXPECT_EQ(e.field, "model") << body;
        }
    }
}

TEST(ApiJsonModels, AModelIsFramedByItsSphereUnlessTheRequestGivesADistance) {
    Model box;
    box.bounds = {glm::dvec3(-1), glm::dvec3(1)};  // radius sqrt(3)
    const RenderRequest r = parseRenderRequest(R"({"width": 64, "height": 64})", {});
    EXPECT_NEAR(resultingView(r, box).distance, std::sqrt(3.0) / std::sin(22.5 * M_PI / 180), 1e-12);
    Model paper = box;
    paper.framed = false;
    EXPECT_EQ(resultingView(r, paper).distance, 8.0);  // the house keeps the paper's 8
    EXPECT_EQ(resultingView(r, builtinHouse()).distance, 8.0);
    const RenderRequest given = parseRenderRequest(R"({"width": 64, "height": 64, "view": {"distance": 6}})", {});
    EXPECT_EQ(resultingView(given, box).distance, 6.0);
    // The frame: each material's own texture and coefficients unless the request names them.
    EXPECT_FALSE(frameSpecFor(r, View{}, box, 0).texture);
    EXPECT_FALSE(frameSpecFor(r, View{}, box, 0).material);
    EXPECT_EQ(frameSpecFor(parseRenderRequest(R"({"texture": "none"})", {}), View{}, box, 0).texture, TextureName::None);
    EXPECT_FALSE(frameSpecFor(parseRenderRequest(R"({"texture": "model"})", {}), View{}, box, 0).texture);
    EXPECT_TRUE(frameSpecFor(parseRenderRequest(R"({"material": {"shininess": 4}})", {}), View{}, box, 3).material);
    EXPECT_EQ(frameSpecFor(r, View{}, box, 3).model, 3);
}

}  // namespace
}  // namespace glserve
