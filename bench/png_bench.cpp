// glserve-png: PNG encoding of rendered frames: the fast engine against the libdeflate path and libpng's
// defaults (png_fast.md), and every engine x level x filter over the accuracy views (png.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "reference/accuracy_views.h"
#include "codec/png_codec.h"
#include "renderer/renderer.h"
#include "renderer/heap_tuning.h"

using namespace glserve;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

double percentile90(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, v.size() * 9 / 10)];
}

struct Scene {
    std::string name, what;
    std::vector<FrameSpec> frames;
};

FrameSpec viewFrame(double yaw, double pitch, double distance, int size) {
    View v;
    v.orientation = fromYawPitchRoll({yaw, pitch, 0.0});
    v.distance = distance;
    return accuracyFrame(v, size, size);
}

std::vector<Scene> scenes(int size) {
    Scene house{"house", "the 22 accuracy views, Phong, brick, no MSAA", {}};
    for (const auto& [name, view] : accuracyViews()) house.frames.push_back(accuracyFrame(view, size, size));
    FrameSpec def = viewFrame(0, 0, 8.0, size);
    def.msaaSamples = 4;
    FrameSpec close = viewFrame(10, 5, 2.2, size);
    close.msaaSamples = 4;
    FrameSpec complex = viewFrame(40, 25, 3.2, size);
    complex.msaaSamples = 4;
    complex.texture = TextureName::Wood;
    complex.light.position = {1.5, 1.0, 1.0};
    complex.material = Material{};
    complex.material->shininess = 8;
    return {house,
            {"default", "the default request until 2026-12-17: front view, MSAA 4, brick", {def}},
            {"close-up", "textured close-up: the front face fills the frame, MSAA 4, brick", {close}},
            {"complex", "wood, corner view at distance 3.2, light off-axis, shininess 8, MSAA 4", {complex}}};
}

struct Engine {
    std::string name;
    PngOptions options;
};

// Every engine encodes every frame `repeats` times, engines alternating
// within each repeat so that a noisy neighbour hits them alike.
void compareEngines(Renderer& renderer, std::ostream& md) {
    const std::vector<Engine> engines = {{"fast", {}},
                                         {"libdeflate 1 none", {1, PngFilter::None, true, PngEngine::Libdeflate}},
                                         {"libpng 6 all (defaults)", {6, PngFilter::All, true, PngEngine::Libpng}}};
    for (int size : {512, 1024, 2048}) {
        for (const Scene& scene : scenes(size)) {
            std::vector<Image> frames;
            for (const FrameSpec& f : scene.frames) frames.push_back(renderer.render(f).image);
            const int repeats = std::max(3, (size == 512 ? 60 : size == 1024 ? 20 : 6) / static_cast<int>(frames.size()));
            std::vector<std::vector<double>> ms(engines.size()), bytes(engines.size());
            long mismatches = 0;
            for (const Image& image : frames)
                for (const Engine& e : engines) encodePng(image, e.options);  // warm-up
            for (int r = 0; r < repeats; ++r)
                for (const Image& image : frames)
                    for (std::size_t e = 0; e < engines.size(); ++e) {
                        if (e == 2 && r >= 3) continue;  // libpng's defaults are slow: three repeats are plenty
                        const auto start = std::chrono::steady_clock::now();
                        const std::string png = encodePng(image, engines[e].options);
                        ms[e].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
                        if (r == 0) {
                            bytes[e].push_back(double(png.size()));
                            if (!(decodePng(png, 8192) == image)) ++mismatches;
                        }
                    }
            md << "### " << scene.name << ", " << size << " x " << size << "\n\n" << scene.what << "; " << frames.size()
               << " frame(s), fast repeated " << repeats << " times each; round-trip mismatches (libpng's decode of each engine's PNG against the frame): "
               << mismatches << ".\n\n| engine | ms median | ms p90 | megapixels/s | KiB (median) | bytes vs libdeflate 1 | time vs libdeflate 1 |\n|---|---|---|---|---|---|---|\n";
            const double refMs = median(ms[1]), refBytes = median(bytes[1]);
            for (std::size_t e = 0; e < engines.size(); ++e) {
                char line[256];
                const double m = median(ms[e]), b = median(bytes[e]);
                std::snprintf(line, sizeof line, "| %s | %.3f | %.3f | %.0f | %.1f | %.2fx | %.2fx |\n", engines[e].name.c_str(), m,
                              percentile90(ms[e]), double(size) * size / 1e6 / (m / 1e3), b / 1024, b / refBytes, m / refMs);
                md << line;
            }
            md << "\n";
            std::fprintf(stderr, "\r%d %-10s", size, scene.name.c_str());
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    glserve::keepFreedHeapMemory();  // as the server does
    const std::string out = argc > 1 ? argv[1] : "bench/results";
    const bool fastOnly = argc > 2 && std::string(argv[2]) == "fast";
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});
    std::filesystem::create_directories(out);
    {
        std::ofstream fast(out + "/png_fast.md");
        fast << "# The fast PNG engine against libdeflate and libpng\n\nMade by `build/release/bench/glserve-png " << out
             << (fastOnly ? " fast" : "") << "` on " << renderer.context().glRenderer()
             << ". Each cell: one encodePng() call, frame already in memory (RGBA, bottom-up, written as RGB). "
                "fast: codec/fast_png.cpp; libdeflate 1 none: our filter pass + libdeflate level 1 (the engine before); "
                "libpng 6 all: libpng's defaults.\n\n";
        compareEngines(renderer, fast);
    }
    if (fastOnly) {
        std::fprintf(stderr, "\rwrote %s/png_fast.md          \n", out.c_str());
        return 0;
    }
    std::ofstream md(out + "/png.md");
    md << "# PNG encoding of rendered frames\n\nMade by `build/release/bench/glserve-png` on " << renderer.context().glRenderer()
       << ". Frames: the " << accuracyViews().size()
       << " accuracy views, Phong, brick, trilinear, no MSAA. Each cell: median over the views of one encode (after a "
          "warm-up encode); size as a share of libpng level 6 with all filters (libpng's defaults).\n\n";
    for (int size : {512, 1024}) {
        std::vector<Image> frames;
        for (const auto& [name, view] : accuracyViews()) {
            FrameSpec f = accuracyFrame(view, size, size);
            frames.push_back(renderer.render(f).image);
        }
        auto measure = [&](const PngOptions& o, double& ms, double& bytes) {
            std::vector<double> t, b;
            for (const Image& image : frames) {
                encodePng(image, o);
                const auto start = std::chrono::steady_clock::now();
                const std::string png = encodePng(image, o);
                t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
                b.push_back(double(png.size()));
            }
            ms = median(t);
            bytes = median(b);
        };
        double baseMs = 0, baseBytes = 0;
        measure({6, PngFilter::All, true, PngEngine::Libpng}, baseMs, baseBytes);
        md << "## " << size << " x " << size << "\n\nBaseline (libpng 6, all): " << baseMs << " ms, " << baseBytes / 1024
           << " KiB.\n\n| engine | level | filter | ms | KiB | size vs baseline | speed vs baseline |\n|---|---|---|---|---|---|---|\n";
        for (PngEngine engine : {PngEngine::Libpng, PngEngine::Libdeflate})
            for (int level : {1, 2, 6})
                for (PngFilter filter : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average, PngFilter::Paeth,
                                         PngFilter::All}) {
                    double ms = 0, bytes = 0;
                    measure({level, filter, true, engine}, ms, bytes);
                    char line[256];
                    std::snprintf(line, sizeof line, "| %s | %d | %s | %.2f | %.0f | %+.1f%% | %.1fx |\n",
                                  std::string(pngEngineName(engine)).c_str(), level, std::string(pngFilterName(filter)).c_str(), ms,
                                  bytes / 1024, (bytes / baseBytes - 1) * 100, baseMs / ms);
                    md << line;
                    std::fprintf(stderr, "\r%d %s %d %-6s", size, std::string(pngEngineName(engine)).c_str(), level,
                                 std::string(pngFilterName(filter)).c_str());
                }
        md << "\n";
    }
    std::fprintf(stderr, "\rwrote %s/png.md          \n", out.c_str());
}
