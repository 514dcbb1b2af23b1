// glserve-ceiling: what one process can do without HTTP: frames per second
// of render + readback alone (the ceiling), and the in-process time of a whole
// frame (render + readback + PNG encode) that a single HTTP client is held to.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "reference/accuracy_views.h"
#include "codec/png_codec.h"
#include "renderer/renderer.h"
#include "renderer/heap_tuning.h"

using namespace glserve;

int main(int argc, char** argv) {
    glserve::keepFreedHeapMemory();  // as the server does
    const int size = argc > 1 ? std::stoi(argv[1]) : 512;
    const double seconds = argc > 2 ? std::stod(argv[2]) : 5.0;
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});
    const auto views = accuracyViews();
    auto frameFor = [&](std::size_t i) {
        FrameSpec f = accuracyFrame(views[i % views.size()].second, size, size);
        f.msaaSamples = 0;  // the load test's setting: Phong, brick, no MSAA
        return f;
    };
    using Clock = std::chrono::steady_clock;
    // Ceiling: render + readback, back to back, reusing the frame buffer.
    Image reuse;
    std::size_t frames = 0;
    const auto start = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
        reuse = renderer.render(frameFor(frames), std::move(reuse)).image;
        ++frames;
    }
    const double ceilingFps = frames / std::chrono::duration<double>(Clock::now() - start).count();

    // One whole frame, as one client sees it without HTTP.
    std::vector<double> whole;
    for (std::size_t i = 0; i < 200; ++i) {
        const auto t = Clock::now();
        RenderedFrame f = renderer.render(frameFor(i), std::move(reuse));
        const std::string png = encodePng(f.image, PngOptions{});
        reuse = std::move(f.image);
        whole.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    std::sort(whole.begin(), whole.end());
    std::printf("GLSERVE_CEILING size=%d fps=%.1f frame_p50_ms=%.3f frame_p90_ms=%.3f renderer=\"%s\"\n", size, ceilingFps,
                whole[whole.size() / 2], whole[whole.size() * 9 / 10], renderer.context().glRenderer().c_str());
}
