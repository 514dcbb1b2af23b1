// Crafted model files refused within their limits: each is loaded in a child process whose peak
// resident memory is measured, so that a loader that allocates before it checks shows.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/model.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uint64_t kSlack = 64ull << 20;  // the process's own growth beside the limit (allocator, tinygltf's JSON)

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kMeasurable = false;  // ASan's shadow memory and quarantine are not the loader's
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kMeasurable = false;
#else
constexpr bool kMeasurable = true;
#endif
#else
constexpr bool kMeasurable = true;
#endif

struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() / ("glserve-loader-memory-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string write(const std::string& name, std::string_view bytes) const {
        std::ofstream(path / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        return (path / name).string();
    }
};

std::uint64_t statusKib(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field, 0) == 0) return std::stoull(line.substr(std::string(field).size()));
    return 0;
}

struct Refusal {
    std::string message;      // the ModelError's text ("" when the file loaded)
    std::uint64_t peakBytes;  // the child's peak resident memory above where it began
};

// Loads `path` in a child process and reports the refusal and the peak memory the attempt took.
Refusal refuseInChild(const std::string& path, const ModelLoadOptions& options) {
    int pipeFds[2];
    if (::pipe(pipeFds) != 0) return {"pipe failed", 0};
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(pipeFds[0]);
        std::ofstream("/proc/self/clear_refs") << "5";  // resets VmHWM to the present resident size
        const std::uint64_t startKib = statusKib("VmRSS:");
        std::string message;
        try {
            loadModel(path, options);
        } catch (const std::exception& e) {
            message = e.what();
        }
        const std::uint64_t peakKib = statusKib("VmHWM:");
        const std::string report = std::to_string((peakKib > startKib ? peakKib - startKib : 0) * 1024) + "\n" + message;
        [[maybe_unused]] const auto n = ::write(pipeFds[1], report.data(), report.size());
        ::_exit(0);
    }
    ::close(pipeFds[1]);
    std::string report;
    char buffer[4096];
    ssize_t n;
    while ((n = ::read(pipeFds[0], buffer, sizeof buffer)) > 0) report.append(buffer, static_cast<std::size_t>(n));
    ::close(pipeFds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || report.empty()) return {"the child died (status " + std::to_string(status) + ")", 0};
    const std::size_t newline = report.find('\n');
    return {report.substr(newline + 1), std::stoull(report.substr(0, newline))};
}

ModelLoadOptions limited(std::uint64_t gpuBytes) {
    ModelLoadOptions o;
    o.decodeImage = textureImageDecoder();
    o.limits.maxGpuBytes = gpuBytes;
    return o;
}

void expectRefusedWithin(const Refusal& r, const std::string& namesLimit, std::uint64_t limitBytes) {
    std::printf("  peak %.1f MiB above the start, bound %.1f MiB: %s\n", double(r.peakBytes) / (1 << 20),
                double(limitBytes + kSlack) / (1 << 20), r.message.c_str());
    EXPECT_NE(r.message.find(namesLimit), std::string::npos) << "the refusal does not name the limit: " << r.message;
    if (kMeasurable) {
        EXPECT_LE(r.peakBytes, limitBytes + kSlack) << "peak " << (r.peakBytes >> 20) << " MiB while refusing: " << r.message;
    }
}

// A glTF whose one mesh of `vertices` positions is drawn by `nodes` nodes (its .bin beside it).
std::string instancingBomb(const TempDir& dir, int vertices, int nodes) {
    std::string bin(static_cast<std::size_t>(vertices) * 12, '\0');
    for (int i = 0; i < vertices; ++i) {
        const float p[3] = {float(i % 97), float(i % 89), float(i % 83)};
        std::memcpy(bin.data() + std::size_t(i) * 12, p, 12);
    }
    dir.write("bomb.bin", bin);
    json doc = {{"asset", {{"version", "2.0"}}},
                {"buffers", {{{"uri", "bomb.bin"}, {"byteLength", bin.size()}}}},
                {"bufferViews", {{{"buffer", 0}, {"byteLength", bin.size()}}}},
                {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", vertices}, {"type", "VEC3"},
                                {"min", {0, 0, 0}}, {"max", {96, 88, 82}}}}},
                {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}}};
    json children = json::array();
    for (int i = 0; i < nodes; ++i) {
        doc["nodes"].push_back({{"mesh", 0}, {"translation", {i, 0, 0}}});
        children.push_back(i);
    }
    doc["scenes"] = {{{"nodes", children}}};
    return dir.write("bomb.gltf", doc.dump());
}

// A 1x1 PNG whose header is rewritten to claim width x height (its CRC made right again).
std::string lyingPng(std::uint32_t width, std::uint32_t height) {
    std::string png = encodePng(Image(1, 1));
    auto put32 = [&](std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) png[at + std::size_t(i)] = static_cast<char>(v >> (24 - 8 * i));
    };
    put32(16, width);  // IHDR's data starts after the signature (8), length (4) and type (4)
    put32(20, height);
    const auto crc = ::crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17);  // type and 13 data bytes
    put32(29, static_cast<std::uint32_t>(crc));
    return png;
}

std::string texturedTriangle(const TempDir& dir, const std::string& image) {
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float uv[6] = {0, 0, 1, 0, 0, 1};
    std::string bin(reinterpret_cast<const char*>(p), 36);
    bin.append(reinterpret_cast<const char*>(uv), 24);
    dir.write("tri.bin", bin);
    dir.write("tex.png", image);
    const json doc = {{"asset", {{"version", "2.0"}}},
                      {"buffers", {{{"uri", "tri.bin"}, {"byteLength", 60}}}},
                      {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}, {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}}}},
                      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                                      {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
                                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}}},
                      {"images", {{{"uri", "tex.png"}}}},
                      {"textures", {{{"source", 0}}}},
                      {"materials", {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}}},
                      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 0}}}}}}},
                      {"nodes", {{{"mesh", 0}}}},
                      {"scenes", {{{"nodes", {0}}}}}};
    return dir.write("tri.gltf", doc.dump());
}

TEST(LoaderMemory, AnInstancingBombIsRefusedBeforeItsCopiesAreMade) {
    // 1.2 MB of positions drawn by 100 nodes: 320 MB once instanced.
    TempDir dir;
    const std::string path = instancingBomb(dir, 99'999, 100);
    const Refusal r = refuseInChild(path, limited(10'000'000));
    expectRefusedWithin(r, "over the limit of 10000000 (max-gpu-bytes)", 10'000'000);
    EXPECT_NE(r.message.find("mesh 0 primitive 0"), std::string::npos) << r.message;
}

TEST(LoaderMemory, APngWhoseHeaderClaimsMorePixelsThanTheBudgetIsNotDecoded) {
    TempDir dir;
    // 16000 x 16000 is inside the side limit asked for here, but 4 GB of float mips over the budget.
    ModelLoadOptions o = limited(64ull << 20);
    o.limits.maxTextureSide = 16384;
    const Refusal r = refuseInChild(texturedTriangle(dir, lyingPng(16000, 16000)), o);
    expectRefusedWithin(r, "16000x16000 pixels, over the", 64ull << 20);
    // 60000 x 60000 at the default side limit: refused by the side, from the header too.
    const Refusal side = refuseInChild(texturedTriangle(dir, lyingPng(60000, 60000)), limited(64ull << 20));
    expectRefusedWithin(side, "60000x60000, over the limit of 8192 a side", 64ull << 20);
}

TEST(LoaderMemory, AnAccessorLargerThanItsBufferIsRefused) {
    TempDir dir;
    const std::string path = instancingBomb(dir, 3, 1);
    json doc = json::parse(std::ifstream(path));
    doc["accessors"][0]["count"] = 1'000'000'000;
    const Refusal r = refuseInChild(dir.write("big.gltf", doc.dump()), limited(10'000'000));
    expectRefusedWithin(r, "run past the end of bufferView 0 (36 bytes)", 10'000'000);
}

TEST(LoaderMemory, AnObjOfTenMillionFacesIsRefusedAtTheBudget) {
    TempDir dir;
    std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    obj.reserve(80'000'000);
    for (int i = 0; i < 10'000'000; ++i) obj += "f 1 2 3\n";
    const std::string path = dir.write("faces.obj", obj);
    ModelLoadOptions o = limited(16ull << 20);
    o.limits.maxTriangles = 100'000'000;  // the GPU budget, not the triangle count, must stop it
    const Refusal r = refuseInChild(path, o);
    // The file itself is read whole (at most maxFileBytes): it is part of what the refusal may cost.
    expectRefusedWithin(r, "over the limit of 16777216 (max-gpu-bytes)", (16ull << 20) + obj.size());
    EXPECT_NE(r.message.find("faces.obj: line "), std::string::npos) << r.message;
}

TEST(LoaderMemory, AFaceOfMillionsOfCornersIsRefusedByItsWords) {
    // One "f 1 1 1 ..." line of 16 million corners (32 MB): every triangle degenerate, so no
    // triangle limit trips; its words, corners and vertices would take some 700 MB.
    TempDir dir;
    std::string obj = "v 0 0 0\nf";
    obj.reserve(40'000'000);
    for (int i = 0; i < 16'000'000; ++i) obj += " 1";
    obj += "\n";
    const Refusal r = refuseInChild(dir.write("face.obj", obj), limited(16ull << 20));
    expectRefusedWithin(r, "more than 1048577 words on one line", (16ull << 20) + obj.size());
}

TEST(LoaderMemory, TheFilesAModelNamesAreBoundedTogether) {
    // A thousand buffers naming one 1 MB file would read it a thousand times.
    TempDir dir;
    dir.write("one.bin", std::string(1 << 20, '\0'));
    json doc = json::parse(std::ifstream(instancingBomb(dir, 3, 1)));
    for (int i = 0; i < 1000; ++i) doc["buffers"].push_back({{"uri", "one.bin"}, {"byteLength", 1 << 20}});
    ModelLoadOptions o = limited(1ull << 30);
    o.limits.maxFileBytes = 32ull << 20;
    const Refusal r = refuseInChild(dir.write("many.gltf", doc.dump()), o);
    expectRefusedWithin(r, "the files a model names may hold 33554432 bytes all together", 32ull << 20);
}

}  // namespace
}  // namespace glserve
