// Replicas behind nginx: three servers that share one store, Debian's nginx in front with the shipped
// deploy/nginx/glserve.conf. An upload through nginx renders the same bytes and ETag on every replica
// at once; a delete is seen by all; one model's frames go to one replica and the house's are spread;
// a replica killed mid-way costs no request.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "server_process.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ServerProcess;

const std::string kNginx = "/usr/sbin/nginx";
const std::string kConf = std::string(GLSERVE_SOURCE_DIR) + "/deploy/nginx/glserve.conf";
const std::string kSpider = "/usr/share/assimp/models/OBJ/spider.obj";

using testing::readFile;

// The replica's per-process prefix of X-Request-Id: which replica answered.
std::string replicaOf(const httplib::Result& r) {
    const std::string id = r->get_header_value("X-Request-Id");
    return id.substr(0, id.find('-'));
}

class ReplicasTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        ASSERT_TRUE(fs::exists(kNginx)) << kNginx << " is missing: scripts/setup.sh installs nginx-light";
        root_ = fs::path(GLSERVE_TEST_OUTPUT_DIR) / ("replicas-" + std::to_string(::getpid()));
        fs::remove_all(root_);
        fs::create_directories(root_);
        // nginx's workers run as an unprivileged user (nobody): its cache and
        // temporary files go where that user can reach, not below a tree that
        // may sit in root's home (a clone in /root is mode 700).
        prefix_ = fs::temp_directory_path() / ("glserve-replicas-nginx-" + std::to_string(::getpid()));
        fs::remove_all(prefix_);
        fs::create_directories(prefix_);
        for (int i = 0; i < 3; ++i)
            replicas_.push_back(std::make_unique<ServerProcess>(std::vector<std::string>{"--store", (root_ / "store").string()}));
        // The shipped configuration, its addresses replaced by this test's ports.
        std::string conf = readFile(kConf);
        for (int i = 0; i < 3; ++i)
            conf = std::regex_replace(conf, std::regex("127\\.0\\.0\\.1:808" + std::to_string(i + 1) + "\\b"),
                                      "127.0.0.1:" + std::to_string(replicas_[i]->port()));
        port_ = testing::freeLoopbackPort();
        conf = std::regex_replace(conf, std::regex("listen 127\\.0\\.0\\.1:8080;"), "listen 127.0.0.1:" + std::to_string(port_) + ";");
        std::ofstream(root_ / "nginx.conf") << conf;
        nginxPid_ = testing::spawnProcess({kNginx, "-c", (root_ / "nginx.conf").string(), "-p", prefix_.string() + "/", "-g",
                                           "daemon off;"},
                                          {}, (root_ / "nginx.log").string());
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (std::chrono::steady_clock::now() < deadline) {
            if (auto r = front().Get("/healthz"); r && r->status == 200) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        FAIL() << "nginx did not answer:\n" << readFile((root_ / "nginx.log").string());
    }
    static void TearDownTestSuite() {
        if (nginxPid_ > 0) {
            ::kill(nginxPid_, SIGTERM);
            ::waitpid(nginxPid_, nullptr, 0);
        }
        replicas_.clear();
        fs::remove_all(root_);
        fs::remove_all(prefix_);
    }
    static httplib::Client front() {
        httplib::Client c("127.0.0.1", port_);
        c.set_read_timeout(60, 0);
        return c;
    }
    static inline std::vector<std::unique_ptr<ServerProcess>> replicas_;
    static inline fs::path root_, prefix_;
    static inline int port_ = 0, nginxPid_ = -1;
};

TEST_F(ReplicasTest, AnUploadThroughNginxRendersTheSameBytesAndETagOnEveryReplicaAtOnce) {
    auto uploaded = front().Post("/models?name=spider", readFile(kSpider), "model/obj");
    ASSERT_TRUE(uploaded);
    ASSERT_EQ(uploaded->status, 201) << uploaded->body;
    const std::string id = json::parse(uploaded->body).at("id");
    const auto answered = std::chrono::steady_clock::now();
    std::set<std::string> bodies, etags;
    for (const auto& replica : replicas_) {
        auto r = replica->client().Get("/render?width=96&height=96&view.yaw=40&model=" + id);
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        bodies.insert(r->body);
        etags.insert(r->get_header_value("ETag"));
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - answered).count();
    EXPECT_EQ(bodies.size(), 1u) << "the replicas drew the upload differently";
    EXPECT_EQ(etags.size(), 1u);
    EXPECT_LT(ms, 1000.0) << "every replica's first frame of the upload took " << ms << " ms";
    auto viaFront = front().Get("/render?width=96&height=96&view.yaw=40&model=" + id);
    ASSERT_TRUE(viaFront);
    EXPECT_EQ(viaFront->body, *bodies.begin());
}

TEST_F(ReplicasTest, ADeleteOnOneReplicaIsSeenByEvery) {
    auto uploaded = replicas_[0]->client().Post("/models", "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 2\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", "model/obj");
    ASSERT_TRUE(uploaded);
    ASSERT_EQ(uploaded->status, 201) << uploaded->body;
    const std::string id = json::parse(uploaded->body).at("id");
    for (const auto& replica : replicas_) EXPECT_EQ(replica->client().Get("/render?width=32&height=32&model=" + id)->status, 200);
    EXPECT_EQ(replicas_[1]->client().Delete("/models/" + id)->status, 204);
    for (const auto& replica : replicas_) {
        EXPECT_EQ(replica->client().Get("/models/" + id)->status, 404);
        EXPECT_EQ(replica->client().Get("/render?width=32&height=32&model=" + id)->status, 400);
    }
}

TEST_F(ReplicasTest, TwoReplicasStoringOneModelAtOnceStoreItOnce) {
    const std::string obj = "# twice\nv 0 0 0\nv 3 0 0\nv 0 3 0\nv 0 0 3\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    auto a = std::async(std::launch::async, [&] { return replicas_[0]->client().Post("/models", obj, "model/obj"); });
    auto b = std::async(std::launch::async, [&] { return replicas_[2]->client().Post("/models", obj, "model/obj"); });
    auto ra = a.get(), rb = b.get();
    ASSERT_TRUE(ra && rb);
    EXPECT_TRUE(ra->status == 200 || ra->status == 201) << ra->body;
    EXPECT_TRUE(rb->status == 200 || rb->status == 201) << rb->body;
    EXPECT_EQ(json::parse(ra->body).at("id"), json::parse(rb->body).at("id"));
    std::size_t copies = 0;
    for (const auto& e : fs::directory_iterator(root_ / "store" / "models"))
        copies += e.path().filename() == json::parse(ra->body).at("id").get<std::string>();
    EXPECT_EQ(copies, 1u);
}

TEST_F(ReplicasTest, OneModelsFramesGoToOneReplicaAndTheHousesAreSpread) {
    auto uploaded = front().Post("/models", readFile(kSpider), "model/obj");
    ASSERT_TRUE(uploaded);
    ASSERT_TRUE(uploaded->status == 200 || uploaded->status == 201) << uploaded->body;
    const std::string id = json::parse(uploaded->body).at("id");
    std::set<std::string> modelReplicas, houseReplicas;
    for (int i = 0; i < 12; ++i) {
        // A new view each time, so that nginx's cache answers none of them.
        auto r = front().Post("/render?model=" + id, json{{"width", 48}, {"height", 48}, {"view", {{"yaw", i * 7}}}}.dump(), "application/json");
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        modelReplicas.insert(replicaOf(r));
        auto h = front().Get("/render?width=48&height=48&view.yaw=" + std::to_string(i * 7 + 1));
        ASSERT_TRUE(h);
        ASSERT_EQ(h->status, 200);
        houseReplicas.insert(replicaOf(h));
    }
    EXPECT_EQ(modelReplicas.size(), 1u) << "one model's frames went to several replicas";
    EXPECT_GE(houseReplicas.size(), 2u) << "the house's frames all went to one replica";
    auto tooBig = front().Post("/render", std::string(70 * 1024, ' '), "application/json");
    ASSERT_TRUE(tooBig);
    EXPECT_EQ(tooBig->status, 413);
}

// Last: it kills a replica. nginx skips it; every frame is answered.
TEST_F(ReplicasTest, AReplicaKilledCostsNoFrame) {
    std::vector<std::string> ids;
    for (int k = 0; k < 6; ++k) {
        std::ostringstream obj;
        obj << "# k" << k << "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
        auto r = front().Post("/models", obj.str(), "model/obj");
        ASSERT_TRUE(r);
        ASSERT_TRUE(r->status == 200 || r->status == 201) << r->body;
        ids.push_back(json::parse(r->body).at("id"));
    }
    ::kill(replicas_[1]->pid(), SIGKILL);
    int failed = 0;
    for (int round = 0; round < 3; ++round)
        for (const auto& id : ids) {
            auto r = front().Get("/render?width=40&height=40&view.pitch=" + std::to_string(round * 11 + 3) + "&model=" + id);
            failed += !r || r->status != 200;
        }
    EXPECT_EQ(failed, 0) << "frames failed with a replica down";
}

}  // namespace
}  // namespace glserve
