// The upload store and the multipart reader: a model appears whole or not at all, leftovers are swept, parts are written as they stream and their names are checked.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "server/multipart_body.h"
#include "store/durable_file.h"
#include "store/model_store.h"
#include "store/sha256.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

struct TempFolder {
    fs::path path = fs::path(GLSERVE_TEST_OUTPUT_DIR) / ("store-" + std::to_string(::getpid()) + "-" +
                                                        std::to_string(std::random_device{}()));
    TempFolder() { fs::create_directories(path); }
    ~TempFolder() { fs::remove_all(path); }
};

std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

void write(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

std::string idOf(char c) { return std::string(64, c); }

TEST(Sha256, MatchesTheStandardVectors) {
    EXPECT_EQ(sha256Hex({}), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const std::string abc = "abc";
    EXPECT_EQ(sha256Hex(std::span(reinterpret_cast<const std::uint8_t*>(abc.data()), abc.size())),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_TRUE(isSha256Hex(idOf('a')));
    EXPECT_FALSE(isSha256Hex(idOf('A')));
    EXPECT_FALSE(isSha256Hex("../etc"));
}

TEST(ModelStore, AModelIsStoredOnceWholeAndDeletedAtOnce) {
    TempFolder root;
    const ModelStore store(root.path.string(), 1 << 30);
    const auto stage = [&](const std::string& text) {
        const std::string staged = store.temporaryPath("stage");
        write(fs::path(staged) / "parts" / "model.obj", text);
        write(fs::path(staged) / "meta.json", "{\"label\": \"" + text + "\"}");
        return staged;
    };
    EXPECT_TRUE(store.commit(stage("first"), idOf('a')));
    const std::string second = stage("second");
    EXPECT_FALSE(store.commit(second, idOf('a'))) << "a second copy of one id was stored";
    EXPECT_FALSE(fs::exists(second)) << "the losing copy was left behind";
    const auto found = store.find(idOf('a'));
    ASSERT_TRUE(found);
    EXPECT_EQ(found->metadata, "{\"label\": \"first\"}");
    EXPECT_EQ(store.list().size(), 1u);
    EXPECT_GT(store.usedBytes(), 0u);
    EXPECT_FALSE(store.find("../models"));

    EXPECT_TRUE(store.remove(idOf('a')));
    EXPECT_FALSE(store.find(idOf('a')));
    EXPECT_FALSE(store.remove(idOf('a')));
    EXPECT_TRUE(fs::is_empty(root.path / "tmp")) << "the deleted model's folder stayed in tmp/";
}

TEST(ModelStore, ASweepRemovesWhatDeadProcessesLeftAndKeepsTheLivingOnes) {
    TempFolder root;
    const ModelStore store(root.path.string(), 1 << 30);
    const std::string mine = store.temporaryPath("upload");
    const std::string host = fs::path(mine).filename().string().substr(0, fs::path(mine).filename().string().find('.'));
    // A pid that is not running: past the kernel's pid_max.
    write(root.path / "tmp" / (host + ".99999999.stage.1"), "half an upload");
    write(root.path / "tmp" / "no-tag-at-all", "a child's temporary file, written just now");
    write(root.path / "tmp" / "old-and-untagged", "left a week ago");
    fs::last_write_time(root.path / "tmp" / "old-and-untagged", fs::file_time_type::clock::now() - std::chrono::hours(24 * 7));
    const std::string living = host + "." + std::to_string(::getppid()) + ".upload.2";  // ctest, alive
    write(root.path / "tmp" / living, "still streaming");
    const auto swept = store.sweep();
    std::vector<std::string> expected{host + ".99999999.stage.1", "old-and-untagged"};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(swept, expected);
    EXPECT_TRUE(fs::exists(root.path / "tmp" / living));
    EXPECT_TRUE(fs::exists(root.path / "tmp" / "no-tag-at-all"));
}

// --- multipart -------------------------------------------------------------

std::string part(const std::string& disposition, const std::string& data) {
    return "--XyZ\r\nContent-Disposition: form-data; " + disposition + "\r\nContent-Type: application/octet-stream\r\n\r\n" + data + "\r\n";
}

MultipartContents split(const TempFolder& folder, const std::string& body) {
    write(folder.path / "body", body);
    return splitMultipart((folder.path / "body").string(), "XyZ", (folder.path / "parts").string());
}

TEST(Multipart, WritesEveryFilePartAndTakesTheLabel) {
    TempFolder folder;
    const std::string bin(5000, '\x01');
    const auto contents =
        split(folder, "preamble\r\n" + part("name=\"file\"; filename=\"box.gltf\"", "{\"asset\":{}}") +
                          part("name=\"file\"; filename=\"textures/box.bin\"", bin) + part("name=\"name\"", "My box") +
                          "--XyZ--\r\nepilogue");
    ASSERT_EQ(contents.files.size(), 2u);
    EXPECT_EQ(contents.files[0].name, "box.gltf");
    EXPECT_EQ(contents.files[1].name, "textures/box.bin");
    EXPECT_EQ(contents.files[1].bytes, bin.size());
    EXPECT_EQ(read(folder.path / "parts" / "box.gltf"), "{\"asset\":{}}");
    EXPECT_EQ(read(folder.path / "parts" / "textures" / "box.bin"), bin);
    EXPECT_EQ(contents.label, "My box");
}

// The reader holds a MiB at a time: a delimiter may straddle two reads, data may hold "--XyZ" without the CRLF.
TEST(Multipart, ADelimiterAcrossReadsAndLookalikesInTheDataAreReadRight) {
    for (const std::size_t size : {(1u << 20) - 9, (1u << 20) - 5, (1u << 20) - 2, (1u << 20) + 3, (2u << 20) + 1}) {
        TempFolder folder;
        std::string data(size, 'a');
        data.replace(size / 2, 7, "\n--XyZ-");
        const auto contents = split(folder, part("name=\"f\"; filename=\"big.stl\"", data) + "--XyZ--\r\n");
        ASSERT_EQ(contents.files.size(), 1u) << size;
        EXPECT_EQ(read(folder.path / "parts" / "big.stl"), data) << size;
    }
}

TEST(Multipart, NamesThatCouldLeaveTheFolderAreRefused) {
    for (const std::string name : {"../x.obj", "/etc/passwd", "a/../../b.obj", "c:x.obj", "./x.obj", "a//b.obj", ""}) {
        TempFolder folder;
        try {
            split(folder, part("name=\"f\"; filename=\"" + name + "\"", "x") + "--XyZ--\r\n");
            ADD_FAILURE() << "\"" << name << "\" was taken";
        } catch (const MultipartError& e) {
            EXPECT_NE(std::string(e.what()).find("is refused as a file name"), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(folder.path / "x.obj"));
    }
    EXPECT_EQ(uploadPartNameError("textures/brick.png"), "");
    EXPECT_NE(uploadPartNameError("a\\b.obj").find("backslash"), std::string::npos);
}

TEST(Multipart, BrokenBodiesAreRefusedWithTheirReason) {
    const auto reason = [](const std::string& body) {
        TempFolder folder;
        try {
            split(folder, body);
        } catch (const MultipartError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(reason("no boundary here").find("boundary never appears"), std::string::npos);
    EXPECT_NE(reason(part("name=\"f\"; filename=\"a.obj\"", "v 0 0 0") + "--XyZ").find("ends after a boundary"), std::string::npos);
    EXPECT_NE(reason("--XyZ\r\nContent-Disposition: form-data; name=\"f\"; filename=\"a.obj\"\r\n\r\nv 0 0 0").find("ends inside part 1"),
              std::string::npos);
    EXPECT_NE(reason(part("name=\"f\"; filename=\"a.obj\"", "1") + part("name=\"g\"; filename=\"a.obj\"", "2") + "--XyZ--")
                  .find("two parts are named \"a.obj\""),
              std::string::npos);
    EXPECT_NE(reason(part("name=\"f\"; filename=\"a\"", "1") + part("name=\"g\"; filename=\"a/b.png\"", "2") + "--XyZ--")
                  .find("both a file and a folder"),
              std::string::npos);
    EXPECT_NE(reason("--XyZ" + std::string(5000, ' ') + "\r\nContent-Disposition: form-data; name=\"name\"\r\n\r\nx\r\n--XyZ--")
                  .find("not followed by CRLF"),
              std::string::npos);
    EXPECT_NE(reason(part("name=\"colour\"", "red") + "--XyZ--").find("field \"colour\" is not one this route takes"),
              std::string::npos);
    EXPECT_NE(reason("--XyZ\r\nContent-Type: text/plain\r\n\r\nx\r\n--XyZ--").find("no Content-Disposition"), std::string::npos);
    EXPECT_EQ(multipartBoundary("model/gltf-binary"), std::nullopt);
    EXPECT_EQ(multipartBoundary("multipart/form-data; boundary=\"a b\""), std::optional<std::string>("a b"));
    EXPECT_THROW(multipartBoundary("multipart/form-data"), MultipartError);
}

}  // namespace
}  // namespace glserve
