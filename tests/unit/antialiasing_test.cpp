// The request's `aa` field (issue 12): names, the old `msaa` beside it, the frame spec, the ETag.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "model/paper_mesh.h"
#include "server/api_json.h"
#include "server/frame_etag.h"
#include "server/render_request.h"

namespace glserve {
namespace {

RenderRequest parse(const char* body) { return parseRenderRequest(body, {}); }

TEST(Antialiasing, EveryNameMapsToItsMethodAndSamples) {
    const std::pair<const char*, AntialiasingChoice> cases[] = {
        {"none", {Antialiasing::Msaa, 0}},          {"msaa2", {Antialiasing::Msaa, 2}},
        {"msaa4", {Antialiasing::Msaa, 4}},         {"msaa2-shader", {Antialiasing::MsaaShader, 2}},
        {"msaa4-shader", {Antialiasing::MsaaShader, 4}}, {"fxaa", {Antialiasing::Fxaa, 0}},
        {"ssaa2", {Antialiasing::Ssaa2, 0}},        {"gpaa", {Antialiasing::Gpaa, 0}},
        {"auto", {Antialiasing::Auto, 0}},
    };
    for (const auto& [name, choice] : cases) {
        const RenderRequest r = parse((std::string(R"({"aa": ")") + name + "\"}").c_str());
        EXPECT_EQ(r.antialiasing, choice.method) << name;
        EXPECT_EQ(r.msaa, choice.msaaSamples) << name;
        EXPECT_EQ(antialiasingName(choice), name);
        const FrameSpec f = frameSpecFor(r, r.view, builtinHouse(), 0);
        EXPECT_EQ(f.antialiasing, choice.method) << name;
        EXPECT_EQ(f.msaaSamples, choice.msaaSamples) << name;
    }
}

TEST(Antialiasing, TheDefaultIsAutoAndTheMsaaFieldKeepsItsMeaning) {
    // bench/results/antialiasing.md: the cheapest method with MSAA 4's edge error or less.
    const RenderRequest byDefault = parse("{}");
    EXPECT_EQ(byDefault.antialiasing, Antialiasing::Auto);
    EXPECT_EQ(byDefault.msaa, 0);
    // `msaa` names blit-resolved MSAA, whatever the default method is.
    for (const int samples : {0, 4}) {
        const RenderRequest r = parse(("{\"msaa\": " + std::to_string(samples) + "}").c_str());
        EXPECT_EQ(r.antialiasing, Antialiasing::Msaa) << samples;
        EXPECT_EQ(r.msaa, samples);
    }
    const RenderRequest two = parse(R"({"msaa": 2})");
    EXPECT_EQ(two.antialiasing, Antialiasing::Msaa);
    EXPECT_EQ(two.msaa, 2);
    EXPECT_EQ(antialiasingName({Antialiasing::Msaa, 1}), "none");  // one sample is none
}

TEST(Antialiasing, BadOrDoubleChoicesNameTheField) {
    for (const char* body : {R"({"aa": "msaa8"})", R"({"aa": 4})", R"({"aa": "fxaa", "msaa": 0})",
                             R"({"aa": "msaa4", "msaa": 4})"}) {
        try {
            parse(body);
            ADD_FAILURE() << body << " was accepted";
        } catch (const RequestError& e) {
            EXPECT_EQ(e.field, "aa") << body;
        }
    }
    try {
        parse(R"({"aa": "smaa"})");
    } catch (const RequestError& e) {
        EXPECT_NE(std::string(e.what()).find("msaa4-shader"), std::string::npos) << e.what();  // lists the names
    }
}

TEST(Antialiasing, TheQueryFormTakesTheNames) {
    const RenderRequest r = renderRequestFromJson(jsonFromQuery({{"aa", "msaa4-shader"}}), {});
    EXPECT_EQ(r.antialiasing, Antialiasing::MsaaShader);
    EXPECT_EQ(r.msaa, 4);
}

TEST(Antialiasing, TheETagTellsMethodsApart) {
    const View view;
    const auto tag = [&](const char* body) { return frameETag(parse(body), view, "gl", 0); };
    EXPECT_NE(tag(R"({"aa": "msaa4"})"), tag(R"({"aa": "msaa4-shader"})"));
    EXPECT_NE(tag(R"({"aa": "none"})"), tag(R"({"aa": "fxaa"})"));
    EXPECT_NE(tag(R"({"aa": "fxaa"})"), tag(R"({"aa": "ssaa2"})"));
    EXPECT_NE(tag(R"({"aa": "gpaa"})"), tag(R"({"aa": "none"})"));
    EXPECT_NE(tag(R"({"aa": "gpaa"})"), tag(R"({"aa": "auto"})"));  // the same bytes for the house, not for a model
    EXPECT_EQ(tag(R"({"aa": "auto"})"), tag("{}"));
    EXPECT_EQ(tag(R"({"aa": "msaa4"})"), tag(R"({"msaa": 4})"));  // the same frame, the same tag
    EXPECT_EQ(tag(R"({"aa": "none"})"), tag(R"({"msaa": 0})"));
}

}  // namespace
}  // namespace glserve
