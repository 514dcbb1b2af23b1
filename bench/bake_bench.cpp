// glserve-bake: what a baked file saves: for each model file, the full load (parse, LOD chains, normal
// maps, clusters, BVH, feature edges) against reading its baked file, the read split into its steps
// (the bytes from disk, the SHA-256 check, the decode), median of N runs each.
// Usage: glserve-bake FILE... [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "bench_main.h"
#include "codec/image_decode.h"
#include "model/model.h"
#include "model/model_codec.h"
#include "store/bake_cache.h"
#include "store/baked_file.h"
#include "store/durable_file.h"
#include "store/sha256.h"

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int run(int argc, char** argv) {
    std::vector<std::string> files;
    int runs = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::stoi(argv[++i]));
        else if (a == "--help") {
            std::cout << "glserve-bake FILE... [--runs N]\n";
            return 0;
        } else files.push_back(a);
    }
    if (files.empty()) {
        std::cerr << "glserve-bake FILE... [--runs N]\n";
        return 2;
    }
    glserve::ModelLoadOptions options;
    options.decodeImage = glserve::textureImageDecoder();
    std::printf("%-28s %9s %10s %10s %9s %8s %8s %8s %9s %7s\n", "model", "triangles", "bake ms", "file MB", "read ms", "disk",
                "sha256", "decode", "cache ms", "ratio");
    for (const std::string& file : files) {
        std::vector<double> bake, read, disk, sha, decode, cached;
        std::vector<std::uint8_t> bytes;
        glserve::Model model;
        for (int r = 0; r < runs; ++r) {
            auto start = Clock::now();
            model = glserve::loadModel(file, options);
            bake.push_back(msSince(start));
        }
        const std::string path = "/tmp/glserve-bake-bench.bake";
        bytes = glserve::bakedFileBytes(model, {}, "bench");
        glserve::writeFileDurably(path, bytes);
        for (int r = 0; r < runs; ++r) {
            auto start = Clock::now();
            const auto baked = glserve::readBakedFile(path, "bench", UINT64_MAX);
            read.push_back(msSince(start));
            start = Clock::now();
            const auto onDisk = glserve::readWholeFile(path, UINT64_MAX);
            disk.push_back(msSince(start));
            start = Clock::now();
            glserve::sha256Hex(onDisk);
            sha.push_back(msSince(start));
            const auto payload = glserve::encodeModel(model);
            start = Clock::now();
            glserve::decodeModel(payload, file);
            decode.push_back(msSince(start));
        }
        const glserve::BakeCache cache("/tmp/glserve-bake-bench-cache", "bench");
        cache.load(file, options);
        for (int r = 0; r < runs; ++r) {
            const auto start = Clock::now();
            const auto loaded = cache.load(file, options);
            cached.push_back(msSince(start));
            if (!loaded.fromCache) throw std::runtime_error(file + ": not read from the cache: " + loaded.why);
        }
        std::string name = file.substr(file.find_last_of('/') + 1);
        std::printf("%-28s %9zu %10.0f %10.1f %9.1f %8.1f %8.1f %8.1f %9.1f %6.0fx\n", name.c_str(), model.triangleCount(), median(bake),
                    bytes.size() / 1048576.0, median(read), median(disk), median(sha), median(decode), median(cached),
                    median(bake) / median(cached));
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return glserve::benchMain("glserve-bake", run, argc, argv); }
