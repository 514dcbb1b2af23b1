// glserve-collision: what the camera's collision costs per request (issue 11, item 4): the surface
// BVH's build, its distance query, and resultingView from far, close and through-the-model views.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_main.h"
#include "codec/image_decode.h"
#include "model/model.h"
#include "testing/shape_gen.h"
#include "model/view_collision.h"
#include "server/render_request.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// Microseconds per call of `f`, one sample per call.
template <typename F>
std::vector<double> timeEach(int n, F&& f) {
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const auto start = Clock::now();
        f(i);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    }
    return us;
}

std::string fmt(const char* format, double v) {
    char s[64];
    std::snprintf(s, sizeof s, format, v);
    return s;
}

struct Case {
    std::string name;
    RenderRequest request;
};

// A far view (framed), a zoom that stops at the surface, a view sent from
// the centre (pulled out along its axis) and a pan across the close-up.
std::vector<Case> cases(const Model& m) {
    std::vector<Case> out;
    RenderRequest framed;
    out.push_back({"framed, no change", framed});
    RenderRequest zoomIn;
    zoomIn.change.zoom = -1e6;
    out.push_back({"zoom all the way in (stops at the surface)", zoomIn});
    RenderRequest centre;
    centre.view.distance = 0.0;
    centre.distanceGiven = true;
    out.push_back({"a view from the centre (pulled out)", centre});
    RenderRequest close;
    close.view = resultingView(zoomIn, m);
    close.distanceGiven = true;
    close.change.panDx = 120;
    close.change.panDy = -80;
    close.change.rotateDx = 40;
    out.push_back({"close-up turned and panned", close});
    return out;
}

int run(int argc, char** argv) {
    std::string out = "bench/results";
    int reps = 2000;
    std::string command = "build/release/bench/glserve-collision";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--reps" && i + 1 < argc) reps = std::stoi(argv[++i]);
        else throw std::runtime_error("usage: glserve-collision [--reps N] [--out DIR]");
        command += " " + a + " " + argv[i];
    }
    ModelLoadOptions load;
    load.decodeImage = textureImageDecoder();
    load.buildLod = false;  // the BVH is over level 0 alone
    std::vector<Model> models;
    models.push_back(loadModel(kBunny, load));
    models.back().name = "bunny";
    models.push_back(loadModel(kEngine, load));
    models.back().name = "engine";
    models.push_back(sphereModel(8));
    models.back().name = "sphere (8 subdivisions)";
    models.back().surface = SurfaceBvh::build(models.back());

    std::ostringstream md;
    md << "# Collision: what the eye's stop at the surface costs\n\n"
       << "Made by `" << command << "` on " << std::thread::hardware_concurrency() << " hardware threads. "
       << "The surface BVH (model/surface_bvh.h) is built once at load over level 0's triangles; each request with a "
          "model runs resultingView (the deltas; a settle along the eye's axis after a turn and last; each move an exact "
          "swept-sphere query) and one distance bound for the near plane (frameSpecFor). Microseconds per call, "
       << reps << " calls each.\n\n"
       << "| model | triangles | BVH nodes | build ms | distance query p50 us | p99 us |\n|---|---|---|---|---|---|\n";
    std::ostringstream views;
    views << "| model | request | resulting distance / radius | p50 us | p99 us |\n|---|---|---|---|---|\n";
    for (const Model& m : models) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        std::vector<glm::dvec3> points(1024);
        for (auto& p : points) p = m.bounds.center() + glm::dvec3(unit(rng), unit(rng), unit(rng)) * m.bounds.radius() * 1.2;
        double sink = 0.0;
        const std::vector<double> query = timeEach(reps, [&](int i) { sink += m.surface.distance(points[std::size_t(i) % points.size()]); });
        md << "| " << m.name << " | " << m.triangleCount() << " | " << m.surface.nodeCount() << " | "
           << fmt("%.0f", m.surface.buildMilliseconds()) << " | " << fmt("%.2f", percentile(query, 0.5)) << " | "
           << fmt("%.2f", percentile(query, 0.99)) << " |\n";
        for (const Case& c : cases(m)) {
            View v;
            const std::vector<double> us = timeEach(reps, [&](int) {
                v = resultingView(c.request, m);
                sink += m.surface.distanceLowerBound(eyePosition(v, m.bounds));
            });
            views << "| " << m.name << " | " << c.name << " | " << fmt("%.4f", v.distance / m.bounds.radius()) << " | "
                  << fmt("%.2f", percentile(us, 0.5)) << " | " << fmt("%.2f", percentile(us, 0.99)) << " |\n";
        }
        if (sink == 42.0) std::cerr << "";  // keeps the queries from being optimised away
    }
    md << "\n## resultingView with collision, per request\n\n" << views.str() << "\n";
    // The worst place for a nearest-point query: the centre of a sphere, every
    // triangle about equally far. The near plane asks only for a bound within 1%.
    {
        const Model& sphere = models.back();
        const glm::dvec3 centre = sphere.bounds.center();
        double sink = 0.0;
        const std::vector<double> exact = timeEach(std::max(reps / 100, 5), [&](int) { sink += sphere.surface.distance(centre); });
        const std::vector<double> bound = timeEach(reps, [&](int) { sink += sphere.surface.distanceLowerBound(centre); });
        md << "## The worst case: the distance from the centre of the " << sphere.triangleCount() << "-triangle sphere\n\n"
           << "| query | value | p50 us | p99 us |\n|---|---|---|---|\n"
           << "| exact (`distance`) | " << fmt("%.6f", sphere.surface.distance(centre)) << " | "
           << fmt("%.1f", percentile(exact, 0.5)) << " | " << fmt("%.1f", percentile(exact, 0.99)) << " |\n"
           << "| a lower bound (`distanceLowerBound`: within 1%, or the best after 4,096 nodes; the near plane's) | "
           << fmt("%.6f", sphere.surface.distanceLowerBound(centre)) << " | " << fmt("%.1f", percentile(bound, 0.5)) << " | "
           << fmt("%.1f", percentile(bound, 0.99)) << " |\n\n";
        if (sink == 42.0) std::cerr << "";
    }
    const std::string text = md.str();
    std::cout << text;
    std::ofstream(out + "/collision.md") << text;
    std::cerr << "wrote " << out << "/collision.md\n";
    return 0;
}

}  // namespace
}  // namespace glserve

int main(int argc, char** argv) { return glserve::benchMain("glserve-collision", glserve::run, argc, argv); }
