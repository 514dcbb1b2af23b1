// glserve-lod: levels of detail (issue 11) by cost and error. For the bunny and
// the engine, every level at 10 distances: triangles drawn, render ms (median of
// warm renders), image error against the full-detail frame of the same view
// (RMSE, max, PSNR, share of pixels over 2/255), the projected error the
// selector computed, and the level it picked; then frustum culling on a close-up
// of the engine, vertex-cache order on and off, and the subdivided sphere from
// 1,280 to 1,310,720 triangles at a fixed coverage. Writes bench/results/lod.md, .csv, .svg.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "bench/bench_main.h"
#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/camera.h"
#include "testing/image_diff.h"
#include "testing/shape_gen.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

struct Options {
    int reps = 9;  // warm renders per frame; the median is reported
    int side = 512;
    std::string out = "bench/results";
    bool quick = false;  // fewer distances and reps, no sphere sweep: a smoke run
    std::string dump;    // non-empty: write the bunny's frames at the default framing (each level, and its difference x8) here
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// One frame rendered `reps` times after an untimed one; the median draw ms (clear + draw, finished).
struct Timed {
    RenderedFrame frame;
    double ms = 0.0;
};
Timed timed(Renderer& renderer, const FrameSpec& f, int reps) {
    Timed t;
    t.frame = renderer.render(f);
    std::vector<double> ms;
    for (int i = 0; i < reps; ++i) ms.push_back(renderer.render(f).drawMs);
    t.ms = median(ms);
    return t;
}

struct Row {
    std::string model;
    double scale = 1.0;       // distance in framing distances
    std::string level;        // "0".."n", or "auto"
    std::size_t triangles = 0;
    double ms = 0.0;
    ImageDiff diff;           // against the full-detail frame
    ImageDiff reference;      // against the double-precision reference (full detail, model/ -> reference/)
    double projected = 0.0;   // px, the largest over primitives drawn
    std::string picked;       // auto: the level(s) chosen, "3" or "0:2,3:40"
};

std::string levelsText(const DrawStats& d) {
    std::string s;
    int distinct = 0;
    for (std::size_t k = 0; k < d.levels.size(); ++k)
        if (d.levels[k] > 0) ++distinct;
    for (std::size_t k = 0; k < d.levels.size(); ++k) {
        if (d.levels[k] == 0) continue;
        if (!s.empty()) s += ' ';
        s += std::to_string(k);
        if (distinct > 1) {
            s += 'x';
            s += std::to_string(d.levels[k]);
        }
    }
    return s;
}

FrameSpec frameAt(int model, const Model& m, double scale, int side, const View& base = View{}) {
    View view = base;
    view.distance = scale * m.bounds.radius() / std::sin(glm::radians(view.fovDegrees) / 2);
    FrameSpec f;
    f.width = f.height = side;
    f.model = model;
    f.msaaSamples = 0;
    f.camera = cameraMatrices(view, m.bounds, 1.0);
    return f;
}

// The plot: render ms (x) against PSNR vs full detail (y) for the bunny's levels at the default framing
// and at 4x, each level a point, the automatic choice ringed.
void writeSvg(const std::string& path, const std::vector<Row>& rows, const std::string& machine) {
    const double W = 760, H = 480, left = 70, right = 170, top = 40, bottom = 60;
    std::vector<const Row*> shown;
    for (const Row& r : rows)
        if ((r.scale == 1.0 || r.scale == 4.0) && (r.model == "bunny" || r.model == "engine")) shown.push_back(&r);
    double maxX = 0;
    for (const Row* r : shown) maxX = std::max(maxX, r->ms);
    const double minY = 20, maxY = 60;  // dB; equal frames (infinite PSNR) sit on the top line
    maxX = std::ceil(maxX * 1.05 / 5) * 5;
    auto px = [&](double ms) { return left + (W - left - right) * ms / maxX; };
    auto py = [&](double db) { return H - bottom - (H - top - bottom) * (std::min(db, maxY) - minY) / (maxY - minY); };
    std::ofstream svg(path);
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
        << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
        << "<text x='" << left << "' y='22' font-size='14'>glserve level of detail: render ms against PSNR vs full detail</text>\n"
        << "<text x='" << left << "' y='" << H - 8 << "' font-size='10' fill='#555'>" << machine.substr(0, 110) << "</text>\n";
    for (double x = 0; x <= maxX + 1e-9; x += 5)
        svg << "<line x1='" << px(x) << "' y1='" << py(minY) << "' x2='" << px(x) << "' y2='" << py(maxY)
            << "' stroke='#ddd'/><text x='" << px(x) << "' y='" << py(minY) + 16 << "' text-anchor='middle'>" << x << "</text>\n";
    for (double y = minY; y <= maxY; y += 5)
        svg << "<line x1='" << px(0) << "' y1='" << py(y) << "' x2='" << px(maxX) << "' y2='" << py(y)
            << "' stroke='#ddd'/><text x='" << px(0) - 6 << "' y='" << py(y) + 4 << "' text-anchor='end'>" << y
            << (y == maxY ? "+" : "") << "</text>\n";
    svg << "<text x='" << (left + W - right) / 2 << "' y='" << H - 26
        << "' text-anchor='middle'>render ms (clear + draw), median, 512x512, no MSAA</text>\n"
        << "<text transform='translate(18," << (top + H - bottom) / 2
        << ") rotate(-90)' text-anchor='middle'>PSNR against the full-detail frame (dB)</text>\n";
    struct Series {
        const char* model;
        double scale;
        const char* color;
    };
    const Series series[] = {{"bunny", 1.0, "#1f77b4"}, {"bunny", 4.0, "#2ca02c"}, {"engine", 1.0, "#d62728"},
                             {"engine", 4.0, "#ff7f0e"}};
    int legend = 0;
    for (const Series& s : series) {
        std::string points;
        for (const Row* r : shown)
            if (r->model == s.model && r->scale == s.scale && r->level != "auto")
                points += std::to_string(px(r->ms)) + "," + std::to_string(py(r->diff.psnrDb)) + " ";
        svg << "<polyline points='" << points << "' fill='none' stroke='" << s.color << "'/>\n";
        for (const Row* r : shown) {
            if (r->model != s.model || r->scale != s.scale) continue;
            const double x = px(r->ms), y = py(r->diff.psnrDb);
            if (r->level == "auto")
                svg << "<circle cx='" << x << "' cy='" << y << "' r='9' fill='none' stroke='black' stroke-width='2'/>\n";
            else
                svg << "<circle cx='" << x << "' cy='" << y << "' r='4' fill='" << s.color << "'/><text x='" << x + 6
                    << "' y='" << y - 5 << "' font-size='10'>" << r->level << "</text>\n";
        }
        svg << "<circle cx='" << W - right + 20 << "' cy='" << top + 16 * legend << "' r='5' fill='" << s.color
            << "'/><text x='" << W - right + 30 << "' y='" << top + 16 * legend + 4 << "'>" << s.model << " at "
            << s.scale << "x</text>\n";
        ++legend;
    }
    svg << "<circle cx='" << W - right + 20 << "' cy='" << top + 16 * legend << "' r='8' fill='none' stroke='black' stroke-width='2'/>"
        << "<text x='" << W - right + 32 << "' y='" << top + 16 * legend + 4 << "'>automatic (1 px)</text>\n</svg>\n";
}

std::string fmt(const char* format, double v) {
    char s[64];
    std::snprintf(s, sizeof s, format, v);
    return s;
}

int run(int argc, char** argv) {
    Options o;
    std::string command = "build/release/bench/glserve-lod";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        command += " " + a;
        if (a == "--quick") o.quick = true;
        else if (a == "--reps" && i + 1 < argc) command += " " + std::string(argv[i + 1]), o.reps = std::stoi(argv[++i]);
        else if (a == "--dump" && i + 1 < argc) command += " " + std::string(argv[i + 1]), o.dump = argv[++i];
        else if (a == "--out" && i + 1 < argc) command += " " + std::string(argv[i + 1]), o.out = argv[++i];
        else throw std::runtime_error("usage: glserve-lod [--quick] [--reps N] [--out DIR]");
    }
    if (o.quick) o.reps = std::min(o.reps, 3);
    const auto started = std::chrono::steady_clock::now();
    ModelLoadOptions load;
    load.decodeImage = textureImageDecoder();
    std::vector<Model> models;
    std::vector<std::string> names = {"bunny", "engine", "bunny-vcache", "engine-vcache"};
    models.push_back(loadModel(kBunny, load));
    models.push_back(loadModel(kEngine, load));
    ModelLoadOptions vcache = load;
    vcache.lod.optimizeVertexCache = true;
    models.push_back(loadModel(kBunny, vcache));
    models.push_back(loadModel(kEngine, vcache));
    // Without normal maps: its section compares vertex normals alone (the bunny drawn with lod.normalMaps off).
    ModelLoadOptions points = load;
    points.lod.prefilterNormals = false;
    points.lod.normalMaps = false;
    models.push_back(loadModel(kBunny, points));
    names.push_back("bunny-point-normals");

    const int firstSphere = int(models.size());
    // The sphere sweep: 1k .. 1M source triangles.
    const std::vector<int> sphereSizes = o.quick ? std::vector<int>{3, 5} : std::vector<int>{3, 4, 5, 6, 7, 8};
    std::vector<double> sphereBuildMs;
    for (int n : sphereSizes) {
        models.push_back(sphereModel(n));
        sphereBuildMs.push_back(buildLodChains(models.back()).milliseconds);
        names.push_back("sphere " + std::to_string(models.back().triangleCount()));
    }
    // For the culling section: the engine without clusters, and with meshlets
    // (reordered, up to 512 triangles) instead of the default runs of 128 in the file's order.
    ModelLoadOptions withoutClusters = load;
    withoutClusters.lod.clusters = false;
    models.push_back(loadModel(kEngine, withoutClusters));
    names.push_back("engine-without-clusters");
    const int engineWithoutClusters = int(models.size()) - 1;
    ModelLoadOptions meshlets = load;
    meshlets.lod.clusterOrder = ClusterOrder::Meshlets;
    meshlets.lod.clusterTriangles = 512;
    models.push_back(loadModel(kEngine, meshlets));
    names.push_back("engine-meshlets");
    const int engineWithMeshlets = int(models.size()) - 1;
    // For "Clusters on every level": the bunny and the engine as they were
    // before it (level 0's clusters in the file's order, the coarser levels
    // whole and as the simplifier wrote them).
    ModelLoadOptions before = load;
    before.lod.clusterOrder = ClusterOrder::FileOrder;
    before.lod.levelClusters = false;
    const int firstBefore = int(models.size());
    for (const std::string& path : {kBunny, kEngine}) {
        models.push_back(loadModel(path, before));
        names.push_back(std::string(path == kBunny ? "bunny" : "engine") + "-before-level-clusters");
    }
    std::vector<const Model*> pointers;
    for (const Model& m : models) pointers.push_back(&m);
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), pointers);
    const std::string machine = renderer.context().glRenderer() + ", " + renderer.context().glVersion() + ", " +
                                std::to_string(std::thread::hardware_concurrency()) + " cores, shared";

    std::vector<Row> rows;
    const std::vector<double> scales =
        o.quick ? std::vector<double>{1, 4} : std::vector<double>{0.7, 1, 1.5, 2, 3, 4, 6, 8, 12, 16};
    for (int model : {0, 1}) {
        const Model& m = models[std::size_t(model)];
        std::size_t chain = 0;
        for (const Primitive& p : m.primitives) chain = std::max(chain, p.lods.size());
        for (double scale : scales) {
            FrameSpec f = frameAt(model, m, scale, o.side);
            f.lod.level = 0;
            const Timed full = timed(renderer, f, o.reps);
            const Image truth = quantized(renderReference(m, f, 1));
            for (int level = -1; level <= int(chain); ++level) {
                f.lod.level = level;
                const Timed t = level == 0 ? full : timed(renderer, f, o.reps);
                Row r;
                r.model = names[std::size_t(model)];
                r.scale = scale;
                r.level = level < 0 ? "auto" : std::to_string(level);
                r.triangles = t.frame.draw.triangles;
                r.ms = t.ms;
                r.diff = diffImages(t.frame.image, full.frame.image);
                r.reference = diffImages(t.frame.image, truth);
                r.projected = t.frame.draw.maxProjectedError;
                r.picked = levelsText(t.frame.draw);
                rows.push_back(r);
                if (!o.dump.empty() && model == 0 && scale == 1.0 && level >= 0) {
                    std::filesystem::create_directories(o.dump);
                    Image diff = t.frame.image;
                    for (int y = 0; y < diff.height; ++y)
                        for (int x = 0; x < diff.width; ++x)
                            for (int c = 0; c < 3; ++c)
                                diff.at(x, y)[c] = std::uint8_t(std::min(255, 8 * std::abs(int(t.frame.image.at(x, y)[c]) -
                                                                                            int(full.frame.image.at(x, y)[c]))));
                    std::ofstream(o.dump + "/bunny_level" + r.level + ".png", std::ios::binary) << encodePng(t.frame.image);
                    std::ofstream(o.dump + "/bunny_level" + r.level + "_diff.png", std::ios::binary) << encodePng(diff);
                }
            }
            std::cerr << names[std::size_t(model)] << " x" << scale << " done\n";
        }
    }

    std::filesystem::create_directories(o.out);
    std::ofstream csv(o.out + "/lod.csv");
    if (!csv) throw std::runtime_error("cannot write " + o.out + "/lod.csv");
    csv << "model,distance_x_framing,level,triangles,render_ms,rmse_255,max_255,psnr_db,over2_share,"
           "ref_rmse_255,ref_max_255,ref_psnr_db,ref_over2_share,projected_px,picked\n";
    for (const Row& r : rows)
        csv << r.model << "," << r.scale << "," << r.level << "," << r.triangles << "," << r.ms << "," << r.diff.rmse * 255
            << "," << r.diff.maxAbs * 255 << "," << r.diff.psnrDb << "," << r.diff.over2 << "," << r.reference.rmse * 255
            << "," << r.reference.maxAbs * 255 << "," << r.reference.psnrDb << "," << r.reference.over2 << ","
            << r.projected << ",\"" << r.picked << "\"\n";

    std::ostringstream md;
    md << "# Level of detail: cost against error\n\n";
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    (void)seconds;
    md << "Made by `flock /tmp/glserve-bench.lock " << command << "` on " << machine << ".\n\n"
       << "512x512, Phong, no MSAA, the model's own materials and textures, the default view (identity orientation) at "
          "a multiple of the framing distance (the server's default distance: the bounding sphere fills the field of "
          "view). **ms**: clear + draw until finished (glFinish), median of "
       << o.reps << " warm renders. **error**: against the full-detail frame (level 0) of the same view, over R, G, B "
          "in 1/255. **projected**: the largest projected error (px) among the primitives drawn, as the selector "
          "computes it. **picked**: the level the automatic choice drew (for several primitives: level x count). "
          "Render + readback + encode are the same for every level and left out. A shared 2-core machine: compare "
          "ms within one run. **ref**: the same frame against the double-precision CPU reference of the full model "
          "(reference/, one sample a pixel as GL without MSAA, quantized to 8 bits), edges included: level 0's ref "
          "error is the renderer's own, a coarser level's adds the simplification's.\n\n";
    // The goals.
    auto find = [&](const std::string& model, double scale, const std::string& level) -> const Row* {
        for (const Row& r : rows)
            if (r.model == model && r.scale == scale && r.level == level) return &r;
        return nullptr;
    };
    md << "## Goals\n\n";
    for (const std::string model : {"bunny", "engine"})
        for (double scale : {1.0, 4.0}) {
            const Row *full = find(model, scale, "0"), *automatic = find(model, scale, "auto");
            if (!full || !automatic) continue;
            md << "- " << model << " at " << scale << "x the framing distance, automatic (1 px): " << automatic->triangles
               << " of " << full->triangles << " triangles, " << fmt("%.2f", automatic->ms) << " ms against "
               << fmt("%.2f", full->ms) << " ms: **" << fmt("%.1f", full->ms / automatic->ms) << "x faster** at PSNR "
               << fmt("%.1f", automatic->diff.psnrDb) << " dB (projected " << fmt("%.2f", automatic->projected)
               << " px, level " << automatic->picked << ")\n";
        }
    // Best level at 35 and 40 dB for the bunny at the default framing.
    for (double db : {35.0, 40.0}) {
        const Row* full = find("bunny", 1.0, "0");
        const Row* best = nullptr;
        for (const Row& r : rows)
            if (r.model == "bunny" && r.scale == 1.0 && r.level != "auto" && r.diff.psnrDb >= db && (!best || r.ms < best->ms))
                best = &r;
        if (full && best)
            md << "- bunny at the default framing, the fastest level at PSNR >= " << db << " dB: level " << best->level << ", "
               << fmt("%.1f", full->ms / best->ms) << "x faster (" << fmt("%.1f", best->diff.psnrDb) << " dB, projected "
               << fmt("%.2f", best->projected) << " px)\n";
    }
    md << "\n";
    for (int model : {0, 1}) {
        md << "## " << names[std::size_t(model)] << "\n\n"
           << "Built at load: " << models[std::size_t(model)].lodBuild.levels << " levels over "
           << models[std::size_t(model)].lodBuild.primitivesWithLevels << " of " << models[std::size_t(model)].primitives.size()
           << " primitives in " << fmt("%.0f", models[std::size_t(model)].lodBuild.milliseconds) << " ms.\n\n"
           << "| distance | level | triangles | ms | RMSE | max | PSNR dB | > 2/255 | ref RMSE | ref max | ref PSNR dB | ref > 2/255 | projected px | picked |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const Row& r : rows) {
            if (r.model != names[std::size_t(model)]) continue;
            const bool automatic = r.level == "auto";
            md << "| " << r.scale << "x | " << (automatic ? "**auto**" : r.level) << " | " << r.triangles << " | "
               << fmt("%.2f", r.ms) << " | " << fmt("%.2f", r.diff.rmse * 255) << " | " << fmt("%.0f", r.diff.maxAbs * 255)
               << " | " << (std::isinf(r.diff.psnrDb) ? std::string("equal") : fmt("%.1f", r.diff.psnrDb)) << " | "
               << fmt("%.1f%%", r.diff.over2 * 100) << " | " << fmt("%.2f", r.reference.rmse * 255) << " | "
               << fmt("%.0f", r.reference.maxAbs * 255) << " | " << fmt("%.1f", r.reference.psnrDb) << " | "
               << fmt("%.1f%%", r.reference.over2 * 100) << " | " << fmt("%.2f", r.projected) << " | " << (automatic ? r.picked : "")
               << " |\n";
        }
        md << "\n";
    }

    // Culling: the engine close-up (a fifth of the framing distance, off centre), full detail, on and off, alternated.
    {
        View close;
        close.offset = {models[1].bounds.radius() * 0.6, models[1].bounds.radius() * 0.25};
        FrameSpec f = frameAt(1, models[1], 0.2, o.side, close);
        f.lod.level = 0;
        FrameSpec off = f;
        off.lod.frustumCull = false;
        off.lod.backFaceCull = false;
        FrameSpec frustumOnly = f;
        frustumOnly.lod.backFaceCull = false;
        FrameSpec unclustered = f;  // the same engine loaded without clusters
        unclustered.model = engineWithoutClusters;
        FrameSpec clustered = f;  // and with meshlets
        clustered.model = engineWithMeshlets;
        FrameSpec autoLod = f;
        autoLod.lod.level = -1;
        struct Variant {
            const char* name;
            const FrameSpec* frame;
            RenderedFrame first;
            std::vector<double> ms;
        };
        std::vector<Variant> variants = {{"none", &off, {}, {}},
                                         {"frustum (primitives and clusters)", &frustumOnly, {}, {}},
                                         {"frustum + back faces, clusters of 128 in the Coherent order (the default: here the file's)", &f, {}, {}},
                                         {"frustum + back faces, meshlets of 512 by sphere and cone", &clustered, {}, {}},
                                         {"the default + automatic LOD", &autoLod, {}, {}},
                                         {"frustum + back faces, no clusters", &unclustered, {}, {}}};
        for (Variant& v : variants) v.first = renderer.render(*v.frame);
        for (int round = 0; round < 3; ++round)
            for (Variant& v : variants) v.ms.push_back(timed(renderer, *v.frame, o.reps).ms);
        const RenderedFrame& fa = variants[2].first;
        const double inView = fa.draw.primitivesDrawn, all = double(models[1].primitives.size());
        md << "## Culling: a close-up of the engine\n\n"
           << "A fifth of the framing distance, offset by (0.6, 0.25) radius: " << fa.draw.primitivesDrawn << " of " << all
           << " primitives in view (" << fmt("%.0f%%", 100 * inView / all) << "), full detail; "
           << "with clusters (LodOptions::clusters), primitives of 2,048 triangles or more are split into clusters "
              "(model/clusters.h: by default runs of 128 triangles in the Coherent order, for the engine its file's; meshlets "
              "reorder them), each culled "
              "by its bounding sphere and, where back faces are culled, its normal cone; medians of 3 alternated rounds.\n\n"
           << "| culling | primitives drawn | clusters culled | triangles | ms |\n|---|---|---|---|---|\n";
        for (const Variant& v : variants)
            md << "| " << v.name << " | " << v.first.draw.primitivesDrawn << " | " << v.first.draw.clustersCulled << " | "
               << v.first.draw.triangles << " | " << fmt("%.2f", median(v.ms)) << " |\n";
        const double none = median(variants[0].ms);
        md << "\nCulling against none: **" << fmt("%.2f", none / median(variants[2].ms)) << "x faster** (without clusters "
           << fmt("%.2f", none / median(variants[5].ms)) << "x, with meshlets " << fmt("%.2f", none / median(variants[3].ms))
           << "x). Frames equal to none: frustum "
           << (variants[1].first.image == variants[0].first.image ? "yes" : "no") << ", the default "
           << (fa.image == variants[0].first.image ? "yes" : "no") << ", with and without clusters "
           << (fa.image == variants[3].first.image && fa.image == variants[5].first.image ? "yes" : "no");
        if (fa.image != variants[0].first.image) {
            const ImageDiff e = diffImages(fa.image, variants[0].first.image);
            md << " (against none: " << fmt("%.2f%%", e.over2 * 100) << " of pixels over 2/255: faces of parts that are not closed)";
        }
        md << ".\n\n";
    }

    // Clusters on every level, in the Coherent order: each model's frames against the same model built as before.
    {
        md << "## Clusters on every level\n\n"
           << "Every level of 2,048 triangles or more is cut into clusters (LodOptions::levelClusters), culled like level 0; "
              "each list's triangles take a Morton curve of their centroids where the file's order is "
           << fmt("%.0f", kLooseOrder)
           << " times looser (ClusterOrder::Coherent, model/clusters.h), which also lays a mapped level's atlas along "
              "the surface. **before**: the same file built with level 0's clusters in the file's order and the coarser "
              "levels whole (the previous default). Views: the default framing and a close-up (0.3x, offset (0.4, 0.2) "
              "radius, yaw -40, pitch 25); levels forced or automatic (1 px). ms: median of 3 alternated rounds; "
              "**PSNR**: now against before (the order moves depth ties only).\n\n"
           << "| model | view | level | triangles before | triangles now | clusters culled now | ms before | ms now | "
              "before / now | PSNR |\n|---|---|---|---|---|---|---|---|---|---|\n";
        for (int model : {0, 1}) {
            const Model& m = models[std::size_t(model)];
            std::size_t chain = 0;
            for (const Primitive& p : m.primitives) chain = std::max(chain, p.lods.size());
            for (int closeUp : {0, 1}) {
                View view{fromYawPitchRoll({-40, 25, 0})};
                if (closeUp) view.offset = {m.bounds.radius() * 0.4, m.bounds.radius() * 0.2};
                std::vector<int> levels = {-1, 0};
                for (int k = 1; k <= int(std::min<std::size_t>(chain, o.quick ? 2 : 5)); ++k) levels.push_back(k);
                for (int level : levels) {
                    FrameSpec now = frameAt(model, m, closeUp ? 0.3 : 1.0, o.side, view);
                    now.lod.level = level;
                    FrameSpec old = now;
                    old.model = firstBefore + model;
                    const RenderedFrame a = renderer.render(now), b = renderer.render(old);
                    std::vector<double> msNow, msBefore;
                    for (int round = 0; round < 3; ++round) {
                        msBefore.push_back(timed(renderer, old, o.reps).ms);
                        msNow.push_back(timed(renderer, now, o.reps).ms);
                    }
                    const ImageDiff d = diffImages(a.image, b.image);
                    md << "| " << names[std::size_t(model)] << " | " << (closeUp ? "close-up" : "framing") << " | "
                       << (level < 0 ? "auto (" + levelsText(a.draw) + ")" : std::to_string(level)) << " | "
                       << b.draw.triangles << " | " << a.draw.triangles << " | " << a.draw.clustersCulled << " | "
                       << fmt("%.2f", median(msBefore)) << " | " << fmt("%.2f", median(msNow)) << " | **"
                       << fmt("%.2f", median(msBefore) / median(msNow)) << "x** | "
                       << (std::isinf(d.psnrDb) ? std::string("equal") : fmt("%.1f", d.psnrDb)) << " |\n";
                }
            }
        }
        md << "\n";
    }

    // Vertex-cache order: the same levels reordered by meshopt_optimizeVertexCache, alternated.
    {
        md << "## Vertex-cache order (meshopt_optimizeVertexCache)\n\n"
           << "The same levels in the simplifier's order and in vertex-cache order, at the default framing, 3 alternated "
              "rounds.\n\n| model | level | ms, simplifier's order | ms, vertex-cache order |\n|---|---|---|---|\n";
        for (int model : {0, 1})
            for (int level : {0, 1, 3}) {
                FrameSpec plain = frameAt(model, models[std::size_t(model)], 1.0, o.side);
                plain.lod.level = level;
                FrameSpec cached = frameAt(model + 2, models[std::size_t(model) + 2], 1.0, o.side);
                cached.lod.level = level;
                std::vector<double> a, b;
                for (int round = 0; round < 3; ++round) {
                    a.push_back(timed(renderer, plain, o.reps).ms);
                    b.push_back(timed(renderer, cached, o.reps).ms);
                }
                md << "| " << names[std::size_t(model)] << " | " << level << " | " << fmt("%.2f", median(a)) << " | "
                   << fmt("%.2f", median(b)) << " |\n";
            }
        md << "\nLevel 0 is not reordered (the file's order) in either; the levels the simplifier wrote are.\n\n";
    }

    // Normals: each level's prefiltered normals (the default) against the full mesh's point samples.
    {
        md << "## Level normals: prefiltered against point samples\n\n"
           << "The bunny at the default framing; the same levels, the same triangles, only the vertex normals differ "
              "(LodOptions::prefilterNormals). PSNR against full detail.\n\n"
              "| level | triangles | PSNR, point-sampled normals | PSNR, prefiltered | > 2/255, point | > 2/255, prefiltered |\n"
              "|---|---|---|---|---|---|\n";
        FrameSpec full = frameAt(0, models[0], 1.0, o.side);
        full.lod.level = 0;
        const Image reference = renderer.render(full).image;
        for (std::size_t level = 1; level <= models[0].primitives[0].lods.size(); ++level) {
            FrameSpec a = frameAt(4, models[4], 1.0, o.side), b = frameAt(0, models[0], 1.0, o.side);
            a.lod.level = b.lod.level = int(level);
            b.lod.normalMaps = false;
            const RenderedFrame fa = renderer.render(a), fb = renderer.render(b);
            const ImageDiff da = diffImages(fa.image, reference), db = diffImages(fb.image, reference);
            md << "| " << level << " | " << fb.draw.triangles << " | " << fmt("%.1f", da.psnrDb) << " | **"
               << fmt("%.1f", db.psnrDb) << "** | " << fmt("%.1f%%", da.over2 * 100) << " | " << fmt("%.1f%%", db.over2 * 100)
               << " |\n";
        }
        md << "\n";
    }

    // Normal maps: the same levels drawn with their baked map (the default) and with their vertex normals alone.
    {
        const Model& mapped = models[0];
        md << "## Normal maps: the same levels with and without\n\n"
           << "The bunny at the default framing (LodOptions::normalMaps, model/normal_map.h): each level's map of the "
              "full surface's normals, one cell of " << load.lod.normalMapCellTexels << "x" << load.lod.normalMapCellTexels
           << " texels a triangle, against the same triangles with their (prefiltered) vertex normals. Baked at load: "
           << mapped.lodBuild.normalMaps << " maps, " << mapped.lodBuild.normalMapTexels << " texels, in "
           << fmt("%.0f", mapped.lodBuild.normalMapMilliseconds) << " ms (of a " << fmt("%.0f", mapped.lodBuild.milliseconds)
           << " ms LOD build). **deviation**: the RMS angle between a level's interpolated vertex normals and its map, what decides "
              "whether it gets one (at least " << load.lod.normalMapMinDeviationDegrees << " degrees). ms: median of 3 "
              "alternated rounds.\n\n"
              "| level | triangles | map | deviation | PSNR without | PSNR with | ms without | ms with |\n"
              "|---|---|---|---|---|---|---|---|\n";
        FrameSpec full = frameAt(0, mapped, 1.0, o.side);
        full.lod.level = 0;
        const Image reference = renderer.render(full).image;
        for (std::size_t level = 1; level <= mapped.primitives[0].lods.size(); ++level) {
            FrameSpec with = frameAt(0, mapped, 1.0, o.side);
            FrameSpec without = with;
            with.lod.level = without.lod.level = int(level);
            without.lod.normalMaps = false;
            std::vector<double> msWith, msWithout;
            Timed a, b;
            for (int round = 0; round < 3; ++round) {
                b = timed(renderer, without, o.reps);
                a = timed(renderer, with, o.reps);
                msWithout.push_back(b.ms);
                msWith.push_back(a.ms);
            }
            const NormalMap* map = mapped.primitives[0].lods[level - 1].normalMap.get();
            md << "| " << level << " | " << a.frame.draw.triangles << " | "
               << (map ? std::to_string(map->width) + "x" + std::to_string(map->height) : std::string("none")) << " | "
               << (map ? fmt("%.1f", map->rmsDeviationDegrees) + " deg" : std::string("")) << " | "
               << fmt("%.1f", diffImages(b.frame.image, reference).psnrDb) << " | **"
               << fmt("%.1f", diffImages(a.frame.image, reference).psnrDb) << "** | " << fmt("%.2f", median(msWithout))
               << " | " << fmt("%.2f", median(msWith)) << " |\n";
        }
        md << "\n";
    }

    // The MSAA 4 request: LOD's gain where every pixel has four samples (auto gives the bunny gpaa now).
    {
        md << "## The MSAA 4 request\n\n"
           << "The bunny at the default framing with `aa: msaa4` (`auto` draws it with gpaa, a dense model with SSAA 2x2): render + resolve ms, "
              "median of 3 alternated rounds; PSNR against full detail with MSAA 4.\n\n"
              "| lod | level | triangles | ms | PSNR dB |\n|---|---|---|---|---|\n";
        FrameSpec full = frameAt(0, models[0], 1.0, o.side);
        full.msaaSamples = 4;
        full.lod.level = 0;
        FrameSpec automatic = full, plain = full;
        automatic.lod.level = plain.lod.level = -1;
        plain.lod.normalMaps = false;
        const std::vector<std::pair<const char*, const FrameSpec*>> cases = {
            {"full detail", &full}, {"automatic", &automatic}, {"automatic, no normal maps", &plain}};
        std::vector<std::vector<double>> ms(cases.size());
        std::vector<RenderedFrame> frames(cases.size());
        for (int round = 0; round < 3; ++round)
            for (std::size_t i = 0; i < cases.size(); ++i) {
                std::vector<double> each;
                for (int rep = 0; rep < o.reps; ++rep) {
                    frames[i] = renderer.render(*cases[i].second);
                    each.push_back(frames[i].drawMs + frames[i].resolveMs);
                }
                ms[i].push_back(median(each));
            }
        for (std::size_t i = 0; i < cases.size(); ++i)
            md << "| " << cases[i].first << " | " << levelsText(frames[i].draw) << " | " << frames[i].draw.triangles << " | "
               << fmt("%.2f", median(ms[i])) << " | "
               << (i == 0 ? std::string("equal") : fmt("%.1f", diffImages(frames[i].image, frames[0].image).psnrDb)) << " |\n";
        md << "\nAutomatic against full detail: **" << fmt("%.1f", median(ms[0]) / median(ms[1])) << "x faster** (without "
           << "normal maps " << fmt("%.1f", median(ms[0]) / median(ms[2])) << "x).\n\n";
    }

    // The sphere: a fixed coverage (the default framing), 1k .. 1M source triangles.
    {
        md << "## Subdivided sphere: render time against source triangles\n\n"
           << "The unit sphere at its framing distance (fixed coverage), automatic LOD against full detail.\n\n"
           << "| source triangles | LOD build ms | auto triangles | auto ms | full ms | PSNR auto vs full |\n|---|---|---|---|---|---|\n";
        double first = 0, last = 0;
        for (std::size_t i = 0; i < sphereSizes.size(); ++i) {
            const int index = firstSphere + int(i);
            FrameSpec f = frameAt(index, models[std::size_t(index)], 1.0, o.side);
            const Timed automatic = timed(renderer, f, o.reps);
            f.lod.level = 0;
            const Timed full = timed(renderer, f, o.reps);
            if (i == 0) first = automatic.ms;
            last = automatic.ms;
            md << "| " << models[std::size_t(index)].triangleCount() << " | " << fmt("%.0f", sphereBuildMs[i]) << " | "
               << automatic.frame.draw.triangles << " | " << fmt("%.2f", automatic.ms) << " | " << fmt("%.2f", full.ms)
               << " | " << fmt("%.1f", diffImages(automatic.frame.image, full.frame.image).psnrDb) << " |\n";
        }
        md << "\nAutomatic LOD, largest against smallest: **" << fmt("%.2f", last / first) << "x** (goal: at most 2x).\n\n";
    }
    md << "![render ms against PSNR](lod.svg)\n";
    if (!(std::ofstream(o.out + "/lod.md") << md.str())) throw std::runtime_error("cannot write " + o.out + "/lod.md");
    writeSvg(o.out + "/lod.svg", rows, machine);
    std::cerr << "wrote " << o.out << "/lod.md, .csv, .svg in "
              << std::lround(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()) << " s\n";
    return 0;
}

}  // namespace
}  // namespace glserve

int main(int argc, char** argv) { return glserve::benchMain("glserve-lod", glserve::run, argc, argv); }
