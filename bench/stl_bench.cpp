// glserve-stl: the STL loader's time on one file, step by step (read, weld, split), before any
// baking (no LOD, BVH or feature edges): the file is read into memory once, then parsed N times.
// Usage: glserve-stl FILE [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "model/model.h"

int main(int argc, char** argv) {
    if (argc < 2 || std::string(argv[1]) == "--help") {
        std::cout << "glserve-stl FILE [--runs N]\n";
        return argc < 2 ? 2 : 0;
    }
    int runs = 5;
    for (int i = 2; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--runs") runs = std::max(1, std::stoi(argv[++i]));
    std::ifstream in(argv[1], std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<double> ms;
    std::vector<std::string> steps;
    glserve::ModelLoadOptions options;
    options.limits.maxFileBytes = bytes.size();
    for (int r = 0; r < runs; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const glserve::Model m = glserve::parseStl(bytes, argv[1], options);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        steps.push_back(m.info.empty() ? "" : m.info.back() + "; " + std::to_string(m.triangleCount()) + " triangles kept");
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t median = std::size_t(std::find(ms.begin(), ms.end(), sorted[sorted.size() / 2]) - ms.begin());
    std::printf("%s: %zu bytes, %d runs: median %.0f ms, min %.0f, max %.0f (parseStl whole: read, weld, split, normals, checks)\n",
                argv[1], bytes.size(), runs, sorted[sorted.size() / 2], sorted.front(), sorted.back());
    std::printf("median run's steps: %s\n", steps[median].c_str());
    return 0;
}
