// glserve-models: in-process render time of loaded models (and the house) by size: the median
// of warm renders (draw + readback, Phong, no MSAA, the model's own textures), triangles, GPU bytes.
// Usage: glserve-models [--sizes 512,1024] [--renders N] [--house] FILE...
// One line per model and size: GLSERVE_MODEL name=... file=... triangles=... gpu_bytes=... size=... render_ms=...
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "bench/bench_main.h"
#include "codec/image_decode.h"
#include "model/camera.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The views bench/models.lua asks for (yaw 7.3 i, pitch 13.1 i - 60), so the in-process and HTTP figures see alike.
View viewAt(int i, const Bounds& bounds, bool house) {
    View v;
    v.orientation = fromYawPitchRoll({std::fmod(i * 7.3, 360.0), std::fmod(i * 13.1, 120.0) - 60.0, 0.0});
    if (!house) v.distance = framingDistance(bounds, v.fovDegrees);  // as a request without view.distance
    return v;
}

struct Entry {
    std::string name, file;
    const Model* model = nullptr;
    std::uint64_t triangles = 0, gpuBytes = 0;
    Bounds bounds;
};

int run(int argc, char** argv) {
    std::vector<int> sizes = {512, 1024};
    int renders = 15;
    bool house = false;
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--sizes" && i + 1 < argc) {
            sizes.clear();
            std::stringstream in(argv[++i]);
            for (std::string s; std::getline(in, s, ',');) sizes.push_back(std::stoi(s));
        } else if (a == "--renders" && i + 1 < argc) {
            renders = std::stoi(argv[++i]);
        } else if (a == "--house") {
            house = true;
        } else if (a == "--help") {
            std::cout << "glserve-models [--sizes 512,1024] [--renders 15] [--house] FILE...\n";
            return 0;
        } else {
            files.push_back(a);
        }
    }
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    std::vector<Model> models;
    models.reserve(files.size());
    for (const std::string& f : files) models.push_back(loadModel(f, options));
    std::vector<const Model*> pointers;
    std::vector<Entry> entries;
    const auto add = [&](const std::string& name, const std::string& file, const Model& m) {
        pointers.push_back(&m);
        entries.push_back({name, file, &m, m.triangleCount(), m.gpuBytes(), m.bounds});
    };
    if (house) add("house", "assets/house.json", builtinHouse());
    for (std::size_t i = 0; i < models.size(); ++i) add(std::filesystem::path(files[i]).stem().string(), files[i], models[i]);
    if (pointers.empty()) {
        std::cerr << "glserve-models: no model given (FILE... or --house)\n";
        return 2;
    }
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), pointers);
    for (int size : sizes)
        for (std::size_t e = 0; e < entries.size(); ++e) {
            const Entry& entry = entries[e];
            const int index = static_cast<int>(e);
            std::vector<double> ms;
            Image reuse;
            for (int i = -2; i < renders; ++i) {  // two warm-up renders: target allocation, first touch
                FrameSpec f;
                f.width = f.height = size;
                f.camera = cameraMatrices(viewAt(std::max(i, 0), entry.bounds, !entry.model->framed), entry.bounds, 1.0);
                f.model = index;
                f.msaaSamples = 0;  // bench/models.lua's setting
                f.lod.level = 0;    // full detail: this bench is about the cost of triangles (bench/lod: the levels)
                RenderedFrame frame = renderer.render(f, std::move(reuse));
                if (i >= 0) ms.push_back(frame.drawMs + frame.resolveMs + frame.readbackMs);
                reuse = std::move(frame.image);
            }
            std::printf("GLSERVE_MODEL name=%s file=%s triangles=%llu gpu_bytes=%llu size=%d render_ms=%.3f renderer=\"%s\"\n",
                        entry.name.c_str(), entry.file.c_str(), static_cast<unsigned long long>(entry.triangles),
                        static_cast<unsigned long long>(entry.gpuBytes), size, median(ms),
                        renderer.context().glRenderer().c_str());
            std::fflush(stdout);
        }
    return 0;
}

}  // namespace
}  // namespace glserve

int main(int argc, char** argv) { return glserve::benchMain("glserve-models", glserve::run, argc, argv); }
