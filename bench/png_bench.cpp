// glserve-png: PNG encoding of rendered frames, every engine x level x filter,
// median time and size over the accuracy views; chooses nothing, prints all.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "reference/accuracy_views.h"
#include "codec/png_codec.h"
#include "renderer/renderer.h"

using namespace glserve;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : "bench/results";
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), builtinHouse());
    std::filesystem::create_directories(out);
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
