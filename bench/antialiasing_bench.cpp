// glserve-antialiasing: the anti-aliasing methods of issue 12 (the request's
// `aa`), each by its cost (render ms: draw + resolve or post pass + readback,
// median of warm renders) and its error against the 8x8-supersampled CPU
// reference of the same view (reference/reference_renderer.h): edge RMSE (the
// silhouette and creases), interior RMSE, all pixels. Writes
// bench/results/antialiasing.md (a table, the rule's pick), .csv and .svg (a plot),
// and the edge error of the main methods on three models (a smooth sphere, the
// bunny and the engine where their Debian packages are installed), which the
// house cannot show.
// Chooses nothing in the code: it says whether the rule's picks agree with the
// request's default, auto (model/frame_spec.h: gpaa for the house; for a
// model chosen per frame, set from AutoAntialiasingGLTest), first set from these tables.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "model/paper_mesh.h"
#include "bench/bench_main.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "testing/shape_gen.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

struct Options {
    std::vector<int> sizes = {512};
    int views = 8;    // of reference/accuracy_views.cpp, spread over the list; 0: all
    int reps = 15;    // warm renders per view, method and round
    int rounds = 3;   // passes over every method, in a rotated order, so drift spreads over all
    std::string out = "bench/results";
    std::string dump;  // non-empty: write each method's frame of the first view, and the truth, as PNGs here
};

const char* const kMethods[] = {"none", "msaa2", "msaa4", "msaa2-shader", "msaa4-shader", "fxaa", "ssaa2", "gpaa"};

struct Row {
    std::string method;
    int size = 0;
    int samples = 0;  // per pixel as drawn (GL's MSAA count, 4 for ssaa2)
    std::vector<double> draw, resolve, readback, total;  // ms, every render
    std::vector<double> edge, interior, all;            // per view, in [0, 1]
    bool skipped = false;
    std::string why;
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double combinedRmse(const FrameError& e) {
    const double n = double(e.interior.pixels + e.edge.pixels);
    if (n == 0) return 0.0;
    return std::sqrt((e.interior.rmse * e.interior.rmse * e.interior.pixels + e.edge.rmse * e.edge.rmse * e.edge.pixels) / n);
}

std::string machineLine(const Renderer& renderer) {
    std::ifstream cpu("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(cpu, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores; " +
           renderer.context().glRenderer() + "; " + renderer.context().glVersion();
}

Options parse(int argc, char** argv) {
    Options o;
    auto list = [](const std::string& s) {
        std::vector<int> v;
        std::stringstream in(s);
        for (std::string item; std::getline(in, item, ',');) v.push_back(std::stoi(item));
        return v;
    };
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&] {
            if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
            return std::string(argv[++i]);
        };
        if (a == "--sizes") o.sizes = list(value());
        else if (a == "--views") o.views = std::stoi(value());
        else if (a == "--reps") o.reps = std::stoi(value());
        else if (a == "--rounds") o.rounds = std::stoi(value());
        else if (a == "--out") o.out = value();
        else if (a == "--dump") o.dump = value();
        else if (a == "--help") {
            std::cout << "glserve-antialiasing [--sizes 512] [--views 8 (0: all 22)] [--reps 15] [--rounds 3] [--out DIR] [--dump DIR]\n";
            std::exit(0);
        } else throw std::invalid_argument("unknown flag " + a);
    }
    if (o.reps < 1 || o.rounds < 1) throw std::invalid_argument("--reps and --rounds must be at least 1");
    return o;
}

// `count` views spread over the fixed list (all of them for 0 or more than there are).
std::vector<std::pair<std::string, View>> pickViews(int count) {
    auto all = accuracyViews();
    if (count <= 0 || count >= int(all.size())) return all;
    std::vector<std::pair<std::string, View>> picked;
    for (int i = 0; i < count; ++i) picked.push_back(all[std::size_t(i) * all.size() / std::size_t(count)]);
    return picked;
}

FrameSpec frameFor(const View& view, int size, const AntialiasingChoice& aa) {
    FrameSpec f = accuracyFrame(view, size, size);
    f.filter = TextureFilter::Bilinear;  // as the ground truth samples the texture
    f.antialiasing = aa.method;
    f.msaaSamples = aa.msaaSamples;
    return f;
}

// Edge error on a model, median and worst over its accuracy views, for the
// methods a request would pick between; no timing (the house's table has it).
struct ModelRow {
    std::string method;
    std::vector<double> edge;  // per view, in [0, 1]
};

std::vector<ModelRow> modelEdgeErrors(const Model& model, int size) {
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&model});
    std::vector<ModelRow> rows;
    for (const char* method : {"none", "msaa4", "gpaa", "ssaa2"}) rows.push_back({method, {}});
    for (const ModelView& view : modelAccuracyViews(model.bounds, size, size)) {
        FrameSpec f = modelAccuracyFrame(model, view, size, size);
        f.filter = TextureFilter::Bilinear;
        const ReferenceFrame truth = renderReference(model, f, 8);
        for (ModelRow& row : rows) {
            const AntialiasingChoice aa = *parseAntialiasing(row.method);
            f.antialiasing = aa.method;
            f.msaaSamples = aa.msaaSamples;
            row.edge.push_back(compareWithReference(renderer.render(f).image, truth, truth).edge.rmse);
        }
        std::fprintf(stderr, "\r%s: view %zu    ", model.name.c_str(), rows.front().edge.size());
    }
    return rows;
}

// The plot: render ms (x) against edge RMSE (y), one labelled point per method and size.
void writeSvg(const std::string& path, const std::vector<Row>& rows, const std::string& machine) {
    const double W = 760, H = 480, left = 70, right = 170, top = 40, bottom = 60;
    double maxX = 0, maxY = 0;
    for (const Row& r : rows)
        if (!r.skipped) {
            maxX = std::max(maxX, median(r.total));
            maxY = std::max(maxY, median(r.edge) * 255);
        }
    // Axes end at a round number past the largest value: steps of 1, 2 or 5 times a power of ten, five or so.
    auto niceStep = [](double top) {
        const double raw = std::max(top, 1e-9) / 5, power = std::pow(10.0, std::floor(std::log10(raw)));
        for (const double m : {1.0, 2.0, 5.0})
            if (raw <= m * power) return m * power;
        return 10 * power;
    };
    const double stepX = niceStep(maxX * 1.05), stepY = niceStep(maxY * 1.05);
    const int ticksX = int(std::ceil(maxX * 1.05 / stepX)), ticksY = int(std::ceil(maxY * 1.05 / stepY));
    maxX = stepX * ticksX;
    maxY = stepY * ticksY;
    auto px = [&](double ms) { return left + (W - left - right) * ms / maxX; };
    auto py = [&](double e) { return H - bottom - (H - top - bottom) * e / maxY; };
    std::ofstream svg(path);
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='12'>\n"
        << "<rect width='100%' height='100%' fill='white'/>\n"
        << "<text x='" << left << "' y='22' font-size='14'>glserve anti-aliasing: cost against edge error</text>\n"
        << "<text x='" << left << "' y='" << H - 8 << "' font-size='10' fill='#555'>" << machine.substr(0, 110) << "</text>\n";
    char label[32];
    for (int i = 0; i <= ticksX; ++i) {  // grid and ticks
        const double xv = stepX * i;
        std::snprintf(label, sizeof label, "%g", xv);
        svg << "<line x1='" << px(xv) << "' y1='" << py(0) << "' x2='" << px(xv) << "' y2='" << py(maxY) << "' stroke='#ddd'/>"
            << "<text x='" << px(xv) << "' y='" << py(0) + 16 << "' text-anchor='middle'>" << label << "</text>\n";
    }
    for (int i = 0; i <= ticksY; ++i) {
        const double yv = stepY * i;
        std::snprintf(label, sizeof label, "%g", yv);
        svg << "<line x1='" << px(0) << "' y1='" << py(yv) << "' x2='" << px(maxX) << "' y2='" << py(yv) << "' stroke='#ddd'/>"
            << "<text x='" << px(0) - 6 << "' y='" << py(yv) + 4 << "' text-anchor='end'>" << label << "</text>\n";
    }
    svg << "<text x='" << (left + W - right) / 2 << "' y='" << H - 26
        << "' text-anchor='middle'>render ms (draw + resolve + readback), median</text>\n"
        << "<text transform='translate(18," << (top + H - bottom) / 2
        << ") rotate(-90)' text-anchor='middle'>edge RMSE against 8x8 supersampling (1/255), median over views</text>\n";
    const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2"};
    int legend = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        if (r.skipped) continue;
        std::size_t m = 0;
        while (m < std::size(kMethods) && r.method != kMethods[m]) ++m;
        const char* color = colors[m % std::size(colors)];
        const double x = px(median(r.total)), y = py(median(r.edge) * 255);
        std::string label = r.method;
        if (rows.size() > std::size(kMethods)) label.append(" ").append(std::to_string(r.size));  // several sizes
        svg << "<circle cx='" << x << "' cy='" << y << "' r='5' fill='" << color << "'/>"
            << "<text x='" << x + 7 << "' y='" << y - 6 << "' font-size='11'>" << label << "</text>\n";
        svg << "<circle cx='" << W - right + 20 << "' cy='" << top + 16 * legend << "' r='5' fill='" << color << "'/>"
            << "<text x='" << W - right + 30 << "' y='" << top + 16 * legend + 4 << "'>" << r.method << " " << r.size << "</text>\n";
        ++legend;
    }
    svg << "</svg>\n";
}

int run(int argc, char** argv) {
    const Options o = parse(argc, argv);
    std::string command = "build/release/bench/glserve-antialiasing";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    const auto started = std::chrono::steady_clock::now();
    const Model& mesh = builtinHouse();
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&mesh});
    const auto views = pickViews(o.views);

    std::vector<Row> rows;
    for (const int size : o.sizes) {
        // The ground truth of each view, on every core while nothing else runs.
        std::vector<std::future<ReferenceFrame>> jobs;
        for (const auto& [name, view] : views) {
            const FrameSpec f = frameFor(view, size, {});
            jobs.push_back(std::async(std::launch::async, [&mesh, f] { return renderReference(mesh, f, 8); }));
        }
        std::vector<ReferenceFrame> truth;
        for (std::size_t v = 0; v < jobs.size(); ++v) {
            std::fprintf(stderr, "\r[%d] ground truth %zu/%zu    ", size, v + 1, jobs.size());
            truth.push_back(jobs[v].get());
        }
        if (!o.dump.empty()) {
            Image t(size, size, 4);
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const glm::dvec3 c = glm::clamp(truth[0].at(x, y), 0.0, 1.0);
                    std::uint8_t* p = t.at(x, y);
                    for (int ch = 0; ch < 3; ++ch) p[ch] = static_cast<std::uint8_t>(std::lround(c[ch] * 255));
                    p[3] = 255;
                }
            std::filesystem::create_directories(o.dump);
            std::ofstream(o.dump + "/truth-" + std::to_string(size) + ".png", std::ios::binary) << encodePng(t, {});
        }
        const std::size_t first = rows.size();
        for (const char* method : kMethods) {
            Row row;
            row.method = method;
            row.size = size;
            const AntialiasingChoice aa = *parseAntialiasing(method);
            if (aa.method == Antialiasing::MsaaShader && !renderer.shaderResolve()) {
                row.skipped = true;
                row.why = "needs GLES 3.1: " + renderer.context().glVersion();
            }
            rows.push_back(row);
        }
        // Error: once per view (the frames are deterministic).
        for (std::size_t m = first; m < rows.size(); ++m) {
            Row& row = rows[m];
            if (row.skipped) continue;
            const AntialiasingChoice aa = *parseAntialiasing(row.method);
            for (std::size_t v = 0; v < views.size(); ++v) {
                const RenderedFrame frame = renderer.render(frameFor(views[v].second, size, aa));
                row.samples = frame.samples;
                if (!o.dump.empty() && v == 0) {
                    std::filesystem::create_directories(o.dump);
                    std::ofstream(o.dump + "/" + row.method + "-" + std::to_string(size) + ".png", std::ios::binary)
                        << encodePng(frame.image, {});
                }
                const FrameError e = compareWithReference(frame.image, truth[v], truth[v]);
                row.edge.push_back(e.edge.rmse);
                row.interior.push_back(e.interior.rmse);
                row.all.push_back(combinedRmse(e));
            }
        }
        // Cost: rounds over every method, each round in another order; within
        // a method's turn one warm-up frame (its target may have been evicted:
        // the cache keeps four), then reps x views timed renders.
        const std::size_t count = rows.size() - first;
        for (int round = 0; round < o.rounds; ++round)
            for (std::size_t k = 0; k < count; ++k) {
                Row& row = rows[first + (k + std::size_t(round) * 3) % count];
                if (row.skipped) continue;
                std::fprintf(stderr, "\r[%d] round %d/%d %-14s", size, round + 1, o.rounds, row.method.c_str());
                const AntialiasingChoice aa = *parseAntialiasing(row.method);
                Image reuse = renderer.render(frameFor(views[0].second, size, aa)).image;
                for (int r = 0; r < o.reps; ++r)
                    for (const auto& [name, view] : views) {
                        RenderedFrame frame = renderer.render(frameFor(view, size, aa), std::move(reuse));
                        row.draw.push_back(frame.drawMs);
                        row.resolve.push_back(frame.resolveMs);
                        row.readback.push_back(frame.readbackMs);
                        row.total.push_back(frame.drawMs + frame.resolveMs + frame.readbackMs);
                        reuse = std::move(frame.image);
                    }
            }
    }
    std::fprintf(stderr, "\rdone                                    \n");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::string machine = machineLine(renderer);

    std::filesystem::create_directories(o.out);
    std::ofstream csv(o.out + "/antialiasing.csv");
    csv << "method,size,samples,draw_ms,resolve_ms,readback_ms,total_ms,edge_rmse_255,interior_rmse_255,all_rmse_255,edge_rmse_max_view_255\n";
    std::ofstream md(o.out + "/antialiasing.md");
    md << "# Anti-aliasing: cost against edge error\n\n"
       << "Made by `" << command << "` in " << std::lround(seconds) << " s on " << machine << ".\n\n"
       << "The request's `aa` (issue 12). The house at " << views.size() << " views of reference/accuracy_views.cpp ("
       << [&] {
              std::string names;
              for (const auto& [name, view] : views) names += (names.empty() ? "" : ", ") + name;
              return names;
          }()
       << "), Phong, brick, **bilinear** texture filtering (as the ground truth samples the texture; the service's "
          "default is trilinear).\n\n"
       << "- **ms**: medians over " << o.rounds << " rounds x " << o.reps << " reps x " << views.size()
       << " views of warm renders (each method's turn starts with an untimed frame). draw: clear + draw (for ssaa2 "
          "at twice the width and height); resolve: the MSAA blit, the SSAA downsample blit, or the post pass (shader resolve, FXAA; "
          "for gpaa the copy of the frame and its edges drawn as lines, whose CPU search is in draw); readback: glReadPixels. total = the three. Encoding is the same for all and left out.\n"
       << "- **error**: against the CPU reference (double precision) at 8x8 samples per pixel, box-filtered: "
          "the anti-aliased ground truth, `renderReference(mesh, frame, 8)`. RMSE in 1/255 over edge pixels "
          "(partly covered, or next to the silhouette or a crease), interior pixels (one face, eroded by one pixel), "
          "and all; medians over the views, and the worst view's edge RMSE.\n"
       << "- **samples**: per pixel as drawn; for MSAA as GL allocated them (GL may give more than asked).\n"
       << "- A benchmark on a shared 2-core machine: the ms are noisy (compare within one run); the errors are exact "
          "(the frames are deterministic).\n\n";
    for (const int size : o.sizes) {
        md << "## " << size << "x" << size << "\n\n"
           << "| aa | samples | draw ms | resolve ms | readback ms | **total ms** | **edge RMSE** | worst view's edge | interior RMSE | all RMSE |\n"
           << "|---|---|---|---|---|---|---|---|---|---|\n";
        const Row* msaa4 = nullptr;
        for (const Row& r : rows)
            if (r.size == size && r.method == "msaa4" && !r.skipped) msaa4 = &r;
        const Row* pick = nullptr;
        for (const Row& r : rows) {
            if (r.size != size) continue;
            char line[512];
            if (r.skipped) {
                std::snprintf(line, sizeof line, "| %s | | | | | skipped: %s | | | | |\n", r.method.c_str(), r.why.c_str());
                md << line;
                continue;
            }
            const double edge = median(r.edge) * 255, worst = *std::max_element(r.edge.begin(), r.edge.end()) * 255;
            std::snprintf(line, sizeof line, "| %s | %d | %.2f | %.2f | %.2f | **%.2f** | **%.2f** | %.2f | %.2f | %.2f |\n",
                          r.method.c_str(), r.samples, median(r.draw), median(r.resolve), median(r.readback), median(r.total),
                          edge, worst, median(r.interior) * 255, median(r.all) * 255);
            md << line;
            csv << r.method << "," << r.size << "," << r.samples << "," << median(r.draw) << "," << median(r.resolve) << ","
                << median(r.readback) << "," << median(r.total) << "," << edge << "," << median(r.interior) * 255 << ","
                << median(r.all) * 255 << "," << worst << "\n";
            if (msaa4 && r.method != "none" && median(r.edge) <= median(msaa4->edge) + 1e-12 &&
                (!pick || median(r.total) < median(pick->total)))
                pick = &r;
        }
        md << "\n";
        for (const Row& r : rows)
            if (r.size == size && r.method == "msaa2" && !r.skipped && r.samples > 2) {
                md << "msaa2 draws " << r.samples << " samples a pixel on this GL (it rounds 2 up to the next count it "
                   << "supports), so here it is msaa" << r.samples << " under another name: the same frame, the same "
                   << "cost but for noise.\n\n";
            }
        if (msaa4 && pick) {
            char line[600];
            std::snprintf(line, sizeof line,
                          "The issue's rule (edge error at most MSAA 4's, least total ms) picks **%s** here: %.2f ms, "
                          "edge %.2f/255, against msaa4's %.2f ms, %.2f/255. %s\n\n",
                          pick->method.c_str(), median(pick->total), median(pick->edge) * 255, median(msaa4->total),
                          median(msaa4->edge) * 255,
                          pick->method == "gpaa" ? "That is what the request's default, auto, draws the house with."
                                                 : "The request's default, auto, draws the house with gpaa: this run "
                                                   "disagrees with it.");
            md << line;
            if (pick != msaa4 && pick->samples == msaa4->samples && pick->edge == msaa4->edge)
                md << "That pick is msaa4's frame (the same samples, the same errors): it differs from msaa4 by "
                      "noise in the ms only, so by this rule msaa4 stays as good a default.\n\n";
        }
    }
    md << "![render ms against edge RMSE](antialiasing.svg)\n";
    md << "\n## Models: edge RMSE (1/255), 256x256\n\n"
          "The house's edges are straight creases and boundaries; a model's are silhouettes of smooth surfaces, "
          "found per view, and the seams of flat-shaded parts (model/feature_edges.h). Each model's accuracy views (reference/accuracy_views.cpp), its own "
          "materials, bilinear, against the 8x8-supersampled reference; median and worst view.\n\n"
          "| model | views | none | msaa4 | **gpaa** | ssaa2 |\n|---|---|---|---|---|---|\n";
    std::vector<Model> models;
    models.push_back(sphereModel(4));
    models.back().name = "sphere (5,120 triangles)";
    // The sample models come from Debian packages (./test installs them); a machine without one skips it.
    const std::pair<const char*, const char*> installed[] = {
        {"/usr/share/glmark2/models/bunny.obj", "bunny (69,666 triangles, automatic LOD)"},
        {"/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
         "engine (121,496 triangles in 115 parts, flat-shaded: every crease a seam)"},
    };
    for (const auto& [path, name] : installed) {
        if (!std::filesystem::exists(path)) continue;
        ModelLoadOptions options;
        options.decodeImage = textureImageDecoder();
        models.push_back(loadModel(path, options));
        models.back().name = name;
    }
    std::string gpaaFails;  // models where gpaa's median edge error is above MSAA 4's
    for (const Model& model : models) {
        const std::vector<ModelRow> rows = modelEdgeErrors(model, 256);
        md << "| " << model.name << " | " << rows.front().edge.size();
        double msaa4 = 0, gpaa = 0;
        for (const ModelRow& r : rows) {
            char cell[80];
            std::snprintf(cell, sizeof cell, r.method == "gpaa" ? " | **%.2f** (worst %.2f)" : " | %.2f (worst %.2f)",
                          median(r.edge) * 255, *std::max_element(r.edge.begin(), r.edge.end()) * 255);
            md << cell;
            if (r.method == "msaa4") msaa4 = median(r.edge);
            if (r.method == "gpaa") gpaa = median(r.edge);
        }
        md << " |\n";
        if (gpaa > msaa4) {
            char why[200];
            std::snprintf(why, sizeof why, "%s%s (%.2f against %.2f)", gpaaFails.empty() ? "" : "; ",
                          model.name.substr(0, model.name.find(' ')).c_str(), gpaa * 255, msaa4 * 255);
            gpaaFails += why;
        }
    }
    md << "\n"
       << (gpaaFails.empty()
               ? std::string("gpaa's edge error is at most MSAA 4's on every model here; the request's default, auto, "
                             "still draws models with MSAA 4 (model/frame_spec.h).")
               : "gpaa's edge error is above MSAA 4's on the " + gpaaFails +
                     ": detail thinner than a pixel, which only samples resolve. So the request's default, auto, "
                     "draws models with MSAA 4 (model/frame_spec.h); `aa: gpaa` asks for the cheaper frame.")
       << "\n\n";
    writeSvg(o.out + "/antialiasing.svg", rows, machine);
    std::cerr << "wrote " << o.out << "/antialiasing.md, .csv, .svg\n";
    return 0;
}

}  // namespace
}  // namespace glserve

int main(int argc, char** argv) { return glserve::benchMain("glserve-antialiasing", glserve::run, argc, argv); }
