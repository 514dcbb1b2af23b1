// Uploads over HTTP: POST /models stores a model once, whole, under the SHA-256 of its parts; it renders as the catalog's copy does; a bake that crashes, hangs or eats memory costs only its child; a kill at any moment loses nothing.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "raw_client.h"
#include "server_process.h"
#include "store/sha256.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ServerProcess;

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kAssimp = "/usr/share/assimp/models/";

using testing::readFile;

// A store of the test's own, removed after.
struct TempStore {
    fs::path path = fs::path(GLSERVE_TEST_OUTPUT_DIR) / ("upload-store-" + std::to_string(::getpid()) + "-" +
                                                        std::to_string(std::random_device{}()));
    ~TempStore() { fs::remove_all(path); }
    std::vector<std::string> stored() const {
        std::vector<std::string> ids;
        if (fs::exists(path / "models"))
            for (const auto& e : fs::directory_iterator(path / "models")) ids.push_back(e.path().filename().string());
        return ids;
    }
    std::size_t temporaries() const {
        std::size_t n = 0;
        if (fs::exists(path / "tmp"))
            for ([[maybe_unused]] const auto& e : fs::directory_iterator(path / "tmp")) ++n;
        return n;
    }
};

// The id the documentation promises, computed here from the parts: for each in
// name order, its name's length and its length as 8-byte little-endian, beside the bytes.
std::string canonicalId(std::vector<std::pair<std::string, std::string>> parts) {
    std::sort(parts.begin(), parts.end());
    std::string form;
    const auto length = [&](std::uint64_t n) {
        for (int i = 0; i < 8; ++i) form += static_cast<char>(n >> (8 * i));
    };
    for (const auto& [name, bytes] : parts) {
        length(name.size());
        form += name;
        length(bytes.size());
        form += bytes;
    }
    return sha256Hex(std::span(reinterpret_cast<const std::uint8_t*>(form.data()), form.size()));
}

std::string multipart(const std::vector<std::pair<std::string, std::string>>& files, const std::string& boundary = "glserveTestBoundary") {
    std::string body;
    for (const auto& [name, bytes] : files)
        body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"file\"; filename=\"" + name +
                "\"\r\nContent-Type: application/octet-stream\r\n\r\n" + bytes + "\r\n";
    return body + "--" + boundary + "--\r\n";
}

const char* kMultipartType = "multipart/form-data; boundary=glserveTestBoundary";

httplib::Result upload(const ServerProcess& server, const std::string& body, const std::string& type, const std::string& query = "") {
    auto client = server.client();
    client.set_read_timeout(60, 0);
    return client.Post("/models" + query, body, type);
}

std::string renderBytes(const ServerProcess& server, const std::string& model, std::string* etag = nullptr) {
    auto r = server.client().Get("/render?width=160&height=120&view.yaw=30&view.pitch=15&model=" + model);
    if (!r || r->status != 200) return "status " + std::to_string(r ? r->status : 0) + ": " + (r ? r->body : "");
    if (etag) *etag = r->get_header_value("ETag");
    return r->body;
}

// A small closed OBJ of its own (an octahedron moved by k), for models that must differ.
std::string octahedron(int k) {
    std::ostringstream obj;
    obj << "# model " << k << "\n";
    const double s = 1.0 + 0.01 * k;
    obj << "v " << s << " 0 0\nv " << -s << " 0 0\nv 0 " << s << " 0\nv 0 " << -s << " 0\nv 0 0 " << s << "\nv 0 0 " << -s << "\n";
    obj << "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
    return obj.str();
}

TEST(UploadHttpTest, AnObjUploadRendersAsTheCatalogsCopyAndIsStoredOnce) {
    TempStore store;
    ServerProcess server({"--store", store.path.string(), "--models", kBunny});
    const std::string bunny = readFile(kBunny);
    auto r = upload(server, bunny, "model/obj", "?name=my%20bunny");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const std::string id = canonicalId({{"model.obj", bunny}});
    EXPECT_EQ(r->get_header_value("Location"), "/models/" + id);
    const json entry = json::parse(r->body);
    EXPECT_EQ(entry.at("id"), id);
    EXPECT_EQ(entry.at("name"), "my bunny");
    EXPECT_EQ(entry.at("triangles"), 69666);

    EXPECT_EQ(renderBytes(server, id), renderBytes(server, "bunny")) << "the upload draws other pixels than the catalog's bunny";

    auto again = upload(server, bunny, "model/obj");
    ASSERT_TRUE(again);
    EXPECT_EQ(again->status, 200) << again->body;
    EXPECT_EQ(json::parse(again->body).at("id"), id);
    EXPECT_EQ(store.stored(), std::vector<std::string>{id});

    auto one = server.client().Get("/models/" + id);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->status, 200);
    EXPECT_EQ(json::parse(one->body).at("triangles"), 69666);
    auto list = server.client().Get("/models");
    ASSERT_TRUE(list);
    EXPECT_NE(list->body.find(id), std::string::npos);
    EXPECT_EQ(store.temporaries(), 0u);
}

TEST(UploadHttpTest, TenConcurrentUploadsOfOneFileStoreOneCopy) {
    TempStore store;
    ServerProcess server({"--store", store.path.string()});
    const std::string obj = octahedron(1);
    std::vector<std::future<std::pair<int, std::string>>> answers;
    for (int i = 0; i < 10; ++i)
        answers.push_back(std::async(std::launch::async, [&] {
            auto r = upload(server, obj, "model/obj");
            return std::pair<int, std::string>(r ? r->status : 0, r && r->status < 300 ? json::parse(r->body).at("id").get<std::string>() : "");
        }));
    std::set<std::string> ids;
    int created = 0;
    for (auto& a : answers) {
        const auto [status, id] = a.get();
        EXPECT_TRUE(status == 200 || status == 201) << status;
        created += status == 201;
        ids.insert(id);
    }
    EXPECT_EQ(created, 1);
    EXPECT_EQ(ids, std::set<std::string>{canonicalId({{"model.obj", obj}})});
    EXPECT_EQ(store.stored().size(), 1u);
}

TEST(UploadHttpTest, AGltfWithItsBufferAndImageAsPartsRendersAsFromItsFolder) {
    TempStore store;
    const std::string folder = kAssimp + "glTF2/BoxTextured-glTF/";
    ServerProcess server({"--store", store.path.string(), "--models", folder + "BoxTextured.gltf"});
    const std::vector<std::pair<std::string, std::string>> parts = {{"BoxTextured.gltf", readFile(folder + "BoxTextured.gltf")},
                                                                    {"BoxTextured0.bin", readFile(folder + "BoxTextured0.bin")},
                                                                    {"CesiumLogoFlat.png", readFile(folder + "CesiumLogoFlat.png")}};
    auto r = upload(server, multipart(parts), kMultipartType);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const json entry = json::parse(r->body);
    EXPECT_EQ(entry.at("textures"), 1);
    EXPECT_EQ(entry.at("id"), canonicalId(parts));
    EXPECT_EQ(renderBytes(server, entry.at("id")), renderBytes(server, "BoxTextured"));
}

// A reference inside an upload resolves only among its parts.
TEST(UploadHttpTest, ReferencesOutsideTheUploadAreRefusedNamingThem) {
    TempStore store;
    ServerProcess server({"--store", store.path.string()});
    for (const std::string uri : {"../../../etc/passwd", "/etc/passwd", "file:///etc/passwd", "http://example.com/a.bin", "sub/../../x.bin"}) {
        const json gltf = {{"asset", {{"version", "2.0"}}},
                           {"buffers", {{{"uri", uri}, {"byteLength", 36}}}},
                           {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
                           {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                                           {"min", {0, 0, 0}}, {"max", {1, 1, 0}}}}},
                           {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
                           {"nodes", {{{"mesh", 0}}}},
                           {"scenes", {{{"nodes", {0}}}}},
                           {"scene", 0}};
        auto r = upload(server, gltf.dump(), "model/gltf+json");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 422) << uri << ": " << r->body;
        EXPECT_NE(r->body.find(json(uri).dump().substr(1, uri.size())), std::string::npos) << uri << ": " << r->body;
    }
    EXPECT_TRUE(store.stored().empty());
    auto obj = upload(server, "mtllib /etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "model/obj");
    ASSERT_TRUE(obj);
    EXPECT_EQ(obj->status, 422) << obj->body;
    EXPECT_NE(obj->body.find("/etc/passwd"), std::string::npos) << obj->body;
}

TEST(UploadHttpTest, HostileFilesAreRefusedWithTheirReason) {
    TempStore store;
    ServerProcess server({"--store", store.path.string()});
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {kAssimp + "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "?filename=IndexOutOfRange.gltf", "IndexOutOfRange.bin"},
        {kAssimp + "glTF2/RecursiveNodes/RecursiveNodes.gltf", "?filename=RecursiveNodes.gltf", ""},
        {kAssimp + "PLY/points.ply", "?filename=points.ply", ""},
        {kAssimp + "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "?filename=BoxWithInfinites.glb", ""},
    };
    for (const auto& [path, query, sibling] : cases) {
        const std::string name = fs::path(path).filename().string();
        auto r = sibling.empty()
                     ? upload(server, readFile(path), "application/octet-stream", query)
                     : upload(server, multipart({{name, readFile(path)}, {sibling, readFile(fs::path(path).parent_path() / sibling)}}), kMultipartType);
        ASSERT_TRUE(r) << path;
        EXPECT_EQ(r->status, 422) << path << ": " << r->body;
        EXPECT_NE(r->body.find(name), std::string::npos) << r->body;
        auto house = server.client().Get("/render?width=64&height=64");
        ASSERT_TRUE(house);
        EXPECT_EQ(house->status, 200);
    }
    EXPECT_TRUE(store.stored().empty());
    EXPECT_EQ(store.temporaries(), 0u);
}

TEST(UploadHttpTest, BodiesPastTheLimitAndUnknownTypesAreRefusedBeforeTheyAreStored) {
    TempStore store;
    ServerProcess server({"--store", store.path.string(), "--max-upload-bytes", "65536"});
    auto big = upload(server, std::string(1 << 20, 'v'), "model/obj");
    ASSERT_TRUE(big);
    EXPECT_EQ(big->status, 413) << big->body;
    auto html = upload(server, "<html>", "text/html");
    ASSERT_TRUE(html);
    EXPECT_EQ(html->status, 415) << html->body;
    auto nameless = upload(server, octahedron(2), "application/octet-stream");
    ASSERT_TRUE(nameless);
    EXPECT_EQ(nameless->status, 400) << nameless->body;
    EXPECT_NE(nameless->body.find("?filename="), std::string::npos);
    auto named = upload(server, octahedron(2), "application/octet-stream", "?filename=octa.obj");
    ASSERT_TRUE(named);
    EXPECT_EQ(named->status, 201) << named->body;
    // A page of another site may not upload (a form POST needs no preflight); the server's own page may.
    auto client = server.client();
    auto crossSite = client.Post("/models", {{"Origin", "https://evil.example"}}, octahedron(9), "model/obj");
    ASSERT_TRUE(crossSite);
    EXPECT_EQ(crossSite->status, 403) << crossSite->body;
    auto ownPage = client.Post("/models", {{"Origin", "http://127.0.0.1:" + std::to_string(server.port())}}, octahedron(9), "model/obj");
    ASSERT_TRUE(ownPage);
    EXPECT_EQ(ownPage->status, 201) << ownPage->body;
    // /models spelled otherwise is not streamed to the store, and says so.
    auto spelled = client.Post("/%6Dodels", octahedron(10), "model/obj");
    ASSERT_TRUE(spelled);
    EXPECT_EQ(spelled->status, 400) << spelled->body;
    auto mismatched = upload(server, octahedron(3), "model/gltf-binary", "?filename=octa.obj");
    ASSERT_TRUE(mismatched);
    EXPECT_EQ(mismatched->status, 400) << mismatched->body;
    EXPECT_EQ(store.temporaries(), 0u);
    EXPECT_EQ(store.stored().size(), 2u);
}

TEST(UploadHttpTest, UploadsNeedTheTokenAndAreOffWithoutAStore) {
    TempStore store;
    ServerProcess guarded({"--store", store.path.string(), "--auth-token", "s3cret"});
    auto anonymous = upload(guarded, octahedron(4), "model/obj");
    ASSERT_TRUE(anonymous);
    EXPECT_EQ(anonymous->status, 401);
    EXPECT_EQ(anonymous->get_header_value("WWW-Authenticate"), "Bearer realm=\"glserve\"");
    auto client = guarded.client();
    client.set_bearer_token_auth("s3cret");
    auto stored = client.Post("/models", octahedron(4), "model/obj");
    ASSERT_TRUE(stored);
    ASSERT_EQ(stored->status, 201) << stored->body;
    const std::string id = json::parse(stored->body).at("id");
    auto anonymousDelete = guarded.client().Delete("/models/" + id);
    ASSERT_TRUE(anonymousDelete);
    EXPECT_EQ(anonymousDelete->status, 401);
    EXPECT_EQ(store.stored().size(), 1u);

    ServerProcess none({"--store", "none"});
    auto off = upload(none, octahedron(4), "model/obj");
    ASSERT_TRUE(off);
    EXPECT_EQ(off->status, 404);
    EXPECT_NE(off->body.find("--store none"), std::string::npos);
}

TEST(UploadHttpTest, DeleteRemovesAnUploadButNeverTheCatalogs) {
    TempStore store;
    ServerProcess server({"--store", store.path.string(), "--models", kAssimp + "OBJ/spider.obj"});
    auto r = upload(server, octahedron(5), "model/obj");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201);
    const std::string id = json::parse(r->body).at("id");
    ASSERT_EQ(renderBytes(server, id).substr(1, 3), "PNG");
    auto gone = server.client().Delete("/models/" + id);
    ASSERT_TRUE(gone);
    EXPECT_EQ(gone->status, 204);
    EXPECT_TRUE(store.stored().empty());
    EXPECT_EQ(server.client().Get("/models/" + id)->status, 404);
    EXPECT_EQ(server.client().Delete("/models/" + id)->status, 404);
    auto render = server.client().Get("/render?model=" + id);
    ASSERT_TRUE(render);
    EXPECT_EQ(render->status, 400) << render->body;
    for (const std::string name : {"house", "spider"}) {
        auto refused = server.client().Delete("/models/" + name);
        ASSERT_TRUE(refused);
        EXPECT_EQ(refused->status, 405) << name;
        EXPECT_EQ(server.client().Get("/models/" + name)->status, 200) << name;
    }
}

TEST(UploadHttpTest, AFullStoreRefusesWith507AndDeletesNothing) {
    TempStore store;
    ServerProcess server({"--store", store.path.string(), "--max-store-bytes", "1000000"});
    auto small = upload(server, octahedron(6), "model/obj");
    ASSERT_TRUE(small);
    ASSERT_EQ(small->status, 201) << small->body;
    auto big = upload(server, readFile(kBunny), "model/obj");
    ASSERT_TRUE(big);
    EXPECT_EQ(big->status, 507) << big->body;
    EXPECT_NE(big->body.find("of its 1000000 bytes"), std::string::npos) << big->body;
    EXPECT_EQ(store.stored().size(), 1u);
}

// The child's faults: each costs one upload a 422, never the server.
TEST(UploadHttpTest, ABakeThatCrashesHangsOrExhaustsMemoryCostsOnlyItsChild) {
    const std::vector<std::tuple<std::vector<std::string>, std::string>> faults = {
        {{"--test-bake-fault", "crash"}, "crashed (SIGSEGV)"},
        {{"--test-bake-fault", "hang", "--bake-timeout-s", "1"}, "took longer than 1 s"},
        {{"--test-bake-fault", "allocate", "--bake-memory-bytes", "536870912"}, "ran out of memory"},
    };
    for (const auto& [flags, reason] : faults) {
        TempStore store;
        std::vector<std::string> all = {"--store", store.path.string()};
        all.insert(all.end(), flags.begin(), flags.end());
        ServerProcess server(all);
        auto r = upload(server, octahedron(7), "model/obj");
        ASSERT_TRUE(r) << reason;
        EXPECT_EQ(r->status, 422) << r->body;
        EXPECT_NE(r->body.find(reason), std::string::npos) << r->body;
        auto house = server.client().Get("/render?width=64&height=64");
        ASSERT_TRUE(house);
        EXPECT_EQ(house->status, 200);
        EXPECT_TRUE(server.alive());
        EXPECT_TRUE(store.stored().empty());
        EXPECT_EQ(store.temporaries(), 0u);
    }
}

TEST(UploadHttpTest, ARestartKeepsEveryModelWithItsBytesAndETag) {
    TempStore store;
    std::vector<std::string> ids;
    std::map<std::string, std::pair<std::string, std::string>> frames;
    {
        ServerProcess server({"--store", store.path.string()});
        for (const std::string& body : {octahedron(8), readFile(kAssimp + "OBJ/spider.obj")}) {
            auto r = upload(server, body, "model/obj");
            ASSERT_TRUE(r);
            ASSERT_EQ(r->status, 201) << r->body;
            ids.push_back(json::parse(r->body).at("id"));
            std::string etag;
            frames[ids.back()].first = renderBytes(server, ids.back(), &etag);
            frames[ids.back()].second = etag;
        }
    }
    ServerProcess again({"--store", store.path.string()});
    auto list = again.client().Get("/models");
    ASSERT_TRUE(list);
    for (const auto& id : ids) {
        EXPECT_NE(list->body.find(id), std::string::npos);
        std::string etag;
        EXPECT_EQ(renderBytes(again, id, &etag), frames[id].first);
        EXPECT_EQ(etag, frames[id].second);
    }
}

// The server is killed (SIGKILL) while an upload streams, bakes or is being
// stored, and started again: the store lists only whole models, each renders,
// and nothing temporary is left once the start has swept.
TEST(UploadHttpTest, KilledAtRandomMomentsTheStoreLosesNothingAndHoldsNoHalfModel) {
    TempStore store;
    std::mt19937 random(2026);
    const std::string bunny = readFile(kBunny);
    constexpr int kKills = 8;
    for (int kill = 0; kill < kKills; ++kill) {
        ServerProcess server({"--store", store.path.string()});
        EXPECT_EQ(store.temporaries(), 0u) << "the start left temporaries after its sweep";
        auto listed = json::parse(server.client().Get("/models")->body).at("models");
        for (const auto& m : listed) {
            if (m.contains("id")) {
                EXPECT_EQ(renderBytes(server, m.at("id")).substr(1, 3), "PNG") << m.dump();
            }
        }
        // A distinct model each time, sent in pieces so that the kill may come while it streams.
        const std::string body = bunny + "# upload " + std::to_string(kill) + "\n";
        const int fd = testing::connectLoopback(server.port());
        ASSERT_GE(fd, 0);
        const std::string head = "POST /models HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: " +
                                 std::to_string(body.size()) + "\r\n\r\n";
        std::thread sender([&] {
            ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
            for (std::size_t at = 0; at < body.size(); at += 256 * 1024) {
                if (::send(fd, body.data() + at, std::min<std::size_t>(256 * 1024, body.size() - at), MSG_NOSIGNAL) < 0) return;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(random() % 1600));
        ::kill(server.pid(), SIGKILL);
        sender.join();
        ::close(fd);
        server.terminate();  // reaps it
    }
    ServerProcess last({"--store", store.path.string()});
    EXPECT_EQ(store.temporaries(), 0u);
    for (const auto& id : store.stored()) EXPECT_EQ(renderBytes(last, id).substr(1, 3), "PNG") << id;
    EXPECT_NE(last.log().find("store: "), std::string::npos);
}

// Forty uploads cycled with room for four at a time: each frame equals the
// first frame of its model, however often it was let go and read again.
TEST(UploadHttpTest, ManyModelsCycledThroughASmallBudgetRenderTheirWarmTwins) {
    TempStore store;
    constexpr int kModels = 40;
    // The octahedron: 288 GPU bytes; 1200 is room for four (the house, 1000, is the catalog's).
    ServerProcess server({"--store", store.path.string(), "--max-gpu-bytes", "1200"});
    std::vector<std::string> ids;
    for (int k = 0; k < kModels; ++k) {
        auto r = upload(server, octahedron(100 + k), "model/obj");
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 201) << r->body;
        ids.push_back(json::parse(r->body).at("id"));
    }
    const int bytes = json::parse(server.client().Get("/models/" + ids[0])->body).at("gpu_bytes");
    ASSERT_LE(4 * bytes, 1200) << "the budget no longer holds four";
    ASSERT_GT(5 * bytes, 1200) << "the budget holds more than four";
    std::map<std::string, std::string> first;
    for (int round = 0; round < 2; ++round)
        for (const auto& id : ids) {
            const std::string frame = renderBytes(server, id);
            ASSERT_EQ(frame.substr(1, 3), "PNG") << frame;
            if (round == 0) {
                first[id] = frame;
            } else {
                EXPECT_EQ(frame, first[id]) << id;
            }
        }
}

}  // namespace
}  // namespace glserve
