// The model catalog over HTTP: --models, GET /models, "model" in a request, its ETag and X-View.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "codec/png_codec.h"
#include "server_process.h"

namespace glserve {
namespace {

using nlohmann::json;
using testing::ServerProcess;

const std::string kAssimp = "/usr/share/assimp/models/";

// A folder of our own: two Debian samples linked in, one hostile file, one
// model under a subfolder; the catalog names them by their relative paths.
std::string modelFolder() {
    const std::filesystem::path dir = std::filesystem::path(GLSERVE_TEST_OUTPUT_DIR) / "models_http";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "sub");
    std::filesystem::copy_file(kAssimp + "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", dir / "box.glb");
    std::filesystem::copy_file(kAssimp + "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", dir / "broken.gltf");
    std::filesystem::copy_file(kAssimp + "glTF2/IndexOutOfRange/IndexOutOfRange.bin", dir / "IndexOutOfRange.bin");
    std::ofstream(dir / "sub" / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    return dir.string();
}

class HttpModelsTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        server_ = new ServerProcess({"--models", modelFolder(), "--models", "/usr/share/glmark2/models/bunny.obj"});
    }
    static void TearDownTestSuite() {
        if (!server_) return;  // the set-up failed, and said why
        EXPECT_EQ(server_->terminate(), 0) << server_->log();
        delete server_;
        server_ = nullptr;
    }
    static httplib::Result post(const json& body) { return server_->client().Post("/render", body.dump(), "application/json"); }
    static inline ServerProcess* server_ = nullptr;
};

TEST_F(HttpModelsTest, ListsEachModelAndEachRefusedFile) {
    auto r = server_->client().Get("/models");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const json body = json::parse(r->body);
    std::map<std::string, json> byName;
    for (const auto& m : body.at("models")) byName[m.at("name")] = m;
    ASSERT_EQ(byName.size(), 4u) << r->body;
    EXPECT_EQ(byName.at("house").at("triangles"), 14);
    EXPECT_EQ(byName.at("bunny").at("triangles"), 69666);
    EXPECT_EQ(byName.at("box").at("textures"), 1);
    EXPECT_EQ(byName.at("sub/tri").at("primitives"), 1);
    EXPECT_GT(byName.at("bunny").at("gpu_bytes").get<long long>(), 69666 * 12);
    EXPECT_EQ(byName.at("box").at("bounds").at("max")[0], 0.5);
    ASSERT_EQ(body.at("refused").size(), 1u) << r->body;
    EXPECT_NE(body["refused"][0].at("path").get<std::string>().find("broken.gltf"), std::string::npos);
    EXPECT_NE(body["refused"][0].at("reason").get<std::string>().find("out of range"), std::string::npos);
    EXPECT_NE(server_->log().find("model refused: "), std::string::npos);
}

// nginx routes by the model in the query (hash $arg_model): a POST may carry it there, and only it.
TEST_F(HttpModelsTest, APostMayNameItsModelInTheQueryAlone) {
    const json body = {{"width", 64}, {"height", 64}, {"view", {{"yaw", 20}}}};
    json named = body;
    named["model"] = "bunny";
    auto inBody = server_->client().Post("/render", named.dump(), "application/json");
    auto inQuery = server_->client().Post("/render?model=bunny", body.dump(), "application/json");
    auto inBoth = server_->client().Post("/render?model=bunny", named.dump(), "application/json");
    ASSERT_TRUE(inBody && inQuery && inBoth);
    ASSERT_EQ(inQuery->status, 200) << inQuery->body;
    EXPECT_EQ(inQuery->body, inBody->body);
    EXPECT_EQ(inBoth->body, inBody->body);
    json other = body;
    other["model"] = "house";
    auto disagree = server_->client().Post("/render?model=bunny", other.dump(), "application/json");
    ASSERT_TRUE(disagree);
    EXPECT_EQ(disagree->status, 400);
    EXPECT_NE(disagree->body.find("is not the body's"), std::string::npos) << disagree->body;
    auto more = server_->client().Post("/render?model=bunny&width=32", body.dump(), "application/json");
    ASSERT_TRUE(more);
    EXPECT_EQ(more->status, 400);
    EXPECT_NE(more->body.find("the query may hold model alone"), std::string::npos) << more->body;
}

TEST_F(HttpModelsTest, RendersAModelFramedAndReproducesItFromXView) {
    auto r = post({{"model", "bunny"}, {"width", 128}, {"height", 128}, {"view", {{"yaw", 20}}}});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json view = json::parse(r->get_header_value("X-View"));
    EXPECT_NEAR(view.at("distance").get<double>(), std::sqrt(2.0 * 2.0 + 1.982466 * 1.982466 + 1.550094 * 1.550094) / 2 /
                                                       std::sin(22.5 * M_PI / 180), 1e-3);
    // X-View sent back with the same model: the same bytes.
    auto again = post({{"model", "bunny"}, {"width", 128}, {"height", 128}, {"view", view}});
    ASSERT_TRUE(again);
    EXPECT_EQ(again->body, r->body);
    EXPECT_EQ(again->get_header_value("ETag"), r->get_header_value("ETag"));
    const Image image = decodePng(r->body);
    EXPECT_GT(image.at(64, 64)[0], 60) << "the bunny's lit middle";
}

// Collision over HTTP: a zoom far past the model stops the eye at the bunny's
// surface (inside its bounding sphere, radius about 1.64), the frame there is
// the bunny close up, not its inside, and asking for more stays put.
TEST_F(HttpModelsTest, AZoomStopsAtTheModelsSurface) {
    auto r = post({{"model", "bunny"}, {"width", 128}, {"height", 128}, {"zoom", -1e6}});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json view = json::parse(r->get_header_value("X-View"));
    const double distance = view.at("distance").get<double>();
    EXPECT_GT(distance, 0.1);
    EXPECT_LT(distance, 1.5);
    const Image image = decodePng(r->body);
    EXPECT_GT(image.at(64, 64)[0], 60) << "the bunny's surface fills the middle";
    auto more = post({{"model", "bunny"}, {"width", 128}, {"height", 128}, {"view", view}, {"zoom", -0.1}});
    ASSERT_TRUE(more);
    ASSERT_EQ(more->status, 200) << more->body;
    EXPECT_NEAR(json::parse(more->get_header_value("X-View")).at("distance").get<double>(), distance, 1e-3 * 1.64);
    // The house keeps its bounding sphere: it stops further out than its own radius.
    auto house = post({{"width", 64}, {"height", 64}, {"zoom", -1e6}});
    ASSERT_TRUE(house);
    EXPECT_GT(json::parse(house->get_header_value("X-View")).at("distance").get<double>(), 2.0);
}

TEST_F(HttpModelsTest, TheModelAndItsChoicesAreInTheETag) {
    auto tag = [](const json& body) {
        auto r = post(body);
        return r ? r->get_header_value("ETag") : std::string("no answer");
    };
    const json base = {{"width", 64}, {"height", 64}};
    json box = base, house = base, boxNone = base, boxRed = base;
    box["model"] = "box";
    boxNone["model"] = "box";
    boxNone["texture"] = "none";
    boxRed["model"] = "box";
    boxRed["material"] = {{"diffuse", {1, 0, 0}}};
    const std::set<std::string> tags = {tag(base), tag(box), tag(boxNone), tag(boxRed)};
    EXPECT_EQ(tags.size(), 4u);
    house["model"] = "house";
    EXPECT_EQ(tag(house), tag(base));
    // The same view of two models: only the models' content tells the tags apart.
    json at5 = base, boxAt5 = base;
    at5["view"] = boxAt5["view"] = {{"distance", 5}};
    boxAt5["model"] = "box";
    auto x = post(at5), y = post(boxAt5);
    ASSERT_TRUE(x && y);
    ASSERT_EQ(x->get_header_value("X-View"), y->get_header_value("X-View"));
    EXPECT_NE(x->get_header_value("ETag"), y->get_header_value("ETag"));
}

TEST_F(HttpModelsTest, AModelsOwnTextureIsTheDefaultAndTheOthersApply) {
    auto frame = [](const json& extra) {
        json body = {{"model", "box"}, {"width", 64}, {"height", 64}};
        body.update(extra);
        auto r = post(body);
        return r && r->status == 200 ? r->body : std::string("failed");
    };
    const std::string own = frame(json::object());
    EXPECT_EQ(frame({{"texture", "model"}}), own);
    EXPECT_NE(frame({{"texture", "none"}}), own);
    EXPECT_NE(frame({{"texture", "brick"}}), own);
    EXPECT_NE(frame({{"material", {{"ambient", {1, 0, 0}}}}}), own);
}

TEST_F(HttpModelsTest, AnUnknownModelIs400WithAHint) {
    auto r = post({{"model", "teapot"}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400);
    const json body = json::parse(r->body);
    EXPECT_EQ(body.at("field"), "model");
    EXPECT_NE(body.at("error").get<std::string>().find("GET /models"), std::string::npos) << r->body;
    auto q = server_->client().Get("/render?model=broken");
    ASSERT_TRUE(q);
    EXPECT_EQ(q->status, 400) << "a refused file is not a model";
    auto t = post({{"model", "box"}, {"texture", "marble"}});
    ASSERT_TRUE(t);
    EXPECT_EQ(t->status, 400);
    EXPECT_EQ(json::parse(t->body).at("field"), "texture");
}

TEST_F(HttpModelsTest, GetRendersAModelByQuery) {
    auto r = server_->client().Get("/render?model=sub/tri&width=32&height=32&texture=none");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
}

}  // namespace
}  // namespace glserve
