// glserve-formats: bytes, encode time and error of each frame format (PNG levels,
// JPEG qualities and subsamplings) on the house at three views; chooses nothing, prints all.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "codec/image_decode.h"
#include "codec/jpeg_codec.h"
#include "codec/png_codec.h"
#include "model/camera.h"
#include "renderer/renderer.h"
#include "renderer/heap_tuning.h"

using namespace glserve;

namespace {

constexpr int kReps = 25;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

double psnrDb(const Image& exact, const Image& lossy) {
    double sum = 0;
    for (int y = 0; y < exact.height; ++y)
        for (int x = 0; x < exact.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = double(exact.at(x, y)[c]) - double(lossy.at(x, y)[c]);
                sum += d * d;
            }
    const double mse = sum / (3.0 * exact.width * exact.height);
    return mse == 0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 / mse);
}

struct Row {
    std::string format;
    double ms = 0, bytes = 0, psnr = 0;
};

// Median encode time over kReps (after one warm-up), the bytes, and the PSNR of the decoded frame.
Row measure(const std::string& format, const Image& frame, const std::function<std::string(const Image&)>& encode,
            const std::function<Image(const std::string&)>& decode) {
    std::string bytes = encode(frame);
    std::vector<double> times;
    for (int i = 0; i < kReps; ++i) {
        const auto start = std::chrono::steady_clock::now();
        bytes = encode(frame);
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    return {format, median(times), double(bytes.size()), psnrDb(frame, decode(bytes))};
}

FrameSpec houseFrame(const View& view, int size) {
    FrameSpec f;
    f.width = f.height = size;
    f.msaaSamples = 4;  // the default request's anti-aliasing until 2026-12-17 (now gpaa; the bytes compress alike)
    f.camera = cameraMatrices(view, builtinHouse().bounds, 1.0);
    return f;
}

constexpr const char* kBunny = "/usr/share/glmark2/models/bunny.obj";  // Debian's glmark2-data

// The bunny framed as the server frames a model: its bounding sphere fills the field of view.
FrameSpec bunnyFrame(const Model& bunny, int size) {
    View view;
    view.orientation = fromYawPitchRoll({20, 10, 0});
    view.distance = framingDistance(bunny.bounds, view.fovDegrees);
    FrameSpec f;
    f.width = f.height = size;
    f.msaaSamples = 4;
    f.camera = cameraMatrices(view, bunny.bounds, 1.0);
    f.model = 0;
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    glserve::keepFreedHeapMemory();  // as the server does
    const std::string out = argc > 1 ? argv[1] : "bench/results";
    std::vector<Model> models;
    if (std::filesystem::exists(kBunny)) {
        ModelLoadOptions options;
        options.decodeImage = textureImageDecoder();
        models.push_back(loadModel(kBunny, options));
    }
    std::vector<const Model*> modelPointers;
    for (const Model& m : models) modelPointers.push_back(&m);
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), modelPointers);
    std::vector<std::pair<std::string, FrameSpec>> views;
    views.emplace_back("front", houseFrame(View{}, 512));
    View turned;
    turned.orientation = fromYawPitchRoll({30, 15, 0});
    views.emplace_back("yaw 30, pitch 15", houseFrame(turned, 512));
    View close = turned;
    close.distance = 4.0;
    views.emplace_back("close-up (distance 4)", houseFrame(close, 512));
    if (!models.empty()) views.emplace_back("the bunny (glmark2-data), framed, yaw 20, pitch 10", bunnyFrame(models[0], 512));

    std::filesystem::create_directories(out);
    std::ofstream md(out + "/formats.md");
    md << "# Frame formats: bytes, encode time, error\n\nMade by `build/release/bench/glserve-formats` on "
       << renderer.context().glRenderer() << ". The house at 512x512, Phong, brick, MSAA 4 (the default request's anti-aliasing when this was made; gpaa since 2026-12-17). "
       << "Encode time: median of " << kReps << " encodes after a warm-up, one thread. PSNR of the decoded frame "
       << "against the exact (PNG) frame over R, G, B.\n\n";
    for (const auto& [name, spec] : views) {
        const Image frame = renderer.render(spec).image;
        std::vector<Row> rows;
        const auto png = [&](const std::string& label, const PngOptions& o) {
            rows.push_back(measure(label, frame, [o](const Image& i) { return encodePng(i, o); },
                                   [](const std::string& b) { return decodePng(b); }));
        };
        png("PNG, the default (our encoder)", PngOptions{});
        for (const auto& [level, filter] : {std::pair{1, PngFilter::None}, {1, PngFilter::Paeth}, {6, PngFilter::Paeth}})
            png("PNG level " + std::to_string(level) + ", filter " + std::string(pngFilterName(filter)) + " (libdeflate)",
                PngOptions{level, filter, true, PngEngine::Libdeflate});
        for (const ChromaSubsampling s : {ChromaSubsampling::S420, ChromaSubsampling::S444})
            for (const int q : {50, 70, 85, 95}) {
                const JpegOptions o{q, s};
                rows.push_back(measure("JPEG quality " + std::to_string(q) + ", " + std::string(chromaSubsamplingName(s)),
                                       frame, [o](const Image& i) { return encodeJpeg(i, o); },
                                       [](const std::string& b) { return decodeJpeg(b); }));
            }
        md << "## " << name << "\n\n| format | KiB | encode ms | PSNR dB | bytes vs PNG default |\n|---|---|---|---|---|\n";
        for (const Row& r : rows) {
            char psnr[16] = "exact";
            if (!std::isinf(r.psnr)) std::snprintf(psnr, sizeof psnr, "%.1f", r.psnr);
            char line[256];
            std::snprintf(line, sizeof line, "| %s | %.1f | %.2f | %s | %.2f |\n", r.format.c_str(), r.bytes / 1024, r.ms,
                          psnr, r.bytes / rows.front().bytes);
            md << line;
        }
        md << "\n";
        std::fprintf(stderr, "%s done\n", name.c_str());
    }
    std::fprintf(stderr, "wrote %s/formats.md\n", out.c_str());
}
