// glserve-accuracy: speed against error. For every setting (shading, MSAA,
// texture filter, size, PNG level) over a fixed set of views: median render,
// readback and encode times, bytes, and the error against the double-precision
// reference (1 sample per pixel: GL against the same formula) and against the
// supersampled ground truth (Phong, bilinear, 8x8 samples: what anti-aliasing
// aims at). Then the same for loaded models (the bunny, a textured glTF) over
// their own views (modelAccuracyViews). Writes Markdown tables, CSVs and a gnuplot plot.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "bench/bench_main.h"
#include "codec/image_decode.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "codec/png_codec.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

struct Options {
    std::vector<int> sizes = {256, 512, 1024};
    std::vector<int> pngLevels = {1, 6};
    int views = 0;  // 0: all
    int reps = 3;
    std::string out = "bench/results";
    std::vector<std::string> models = {"/usr/share/glmark2/models/bunny.obj",
                                       "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf"};
    std::vector<int> modelSizes = {512};
};

struct Setting {
    Shading shading;
    int msaa;
    TextureFilter filter;
    int size;
};

std::string filterName(TextureFilter f) {
    return f == TextureFilter::Nearest ? "nearest" : f == TextureFilter::Bilinear ? "bilinear" : "trilinear";
}

std::string label(const Setting& s) {
    return std::string(shadingString(s.shading)) + " msaa" + std::to_string(s.msaa) + " " + filterName(s.filter) + " " +
           std::to_string(s.size);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double millisecondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// RMSE over interior and edge pixels together.
double combinedRmse(const FrameError& e) {
    const double n = double(e.interior.pixels + e.edge.pixels);
    if (n == 0) return 0.0;
    return std::sqrt((e.interior.rmse * e.interior.rmse * e.interior.pixels + e.edge.rmse * e.edge.rmse * e.edge.pixels) / n);
}

struct Row {
    Setting setting;
    double drawMs = 0, readbackMs = 0;
    std::map<int, double> encodeMs, bytes;  // by PNG level
    double interiorMaxOwn = 0, interiorPsnrOwnMin = 1e9;  // GL against the reference of the same formula
    double interiorRmsePhong = 0;                         // median; Gouraud against the Phong reference
    double truthInteriorRmse = 0, truthEdgeRmse = 0, truthRmse = 0, truthPsnr = 0;  // medians against the ground truth
};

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
        else if (a == "--png-levels") o.pngLevels = list(value());
        else if (a == "--views") o.views = std::stoi(value());
        else if (a == "--reps") o.reps = std::stoi(value());
        else if (a == "--out") o.out = value();
        else if (a == "--models") {
            o.models.clear();
            std::stringstream in(value());
            for (std::string item; std::getline(in, item, ',');)
                if (!item.empty()) o.models.push_back(item);
        } else if (a == "--model-sizes") o.modelSizes = list(value());
        else if (a == "--help") {
            std::cout << "glserve-accuracy [--sizes 256,512,1024] [--png-levels 1,6] [--views N] [--reps 3] [--out DIR]\n"
                         "                 [--models FILE,FILE ('' for none)] [--model-sizes 512]\n";
            std::exit(0);
        } else throw std::invalid_argument("unknown flag " + a);
    }
    return o;
}

// The paper's figure 3: a light close to the front face, untextured, where the
// highlight falls between vertices. Gouraud against the Phong reference there.
std::string closeLightLine(Renderer& renderer) {
    FrameSpec f = accuracyFrame(View{}, 512, 512);
    f.texture = TextureName::None;
    f.material = Material{};
    f.material->diffuse = glm::dvec3(0.5);
    f.light.position = glm::dvec3(0.5, 0.0, -3.0);
    f.shading = Shading::Gouraud;
    const Image gouraud = renderer.render(f).image;
    f.shading = Shading::Phong;
    const Image phong = renderer.render(f).image;
    const ReferenceFrame reference = renderReference(builtinHouse(), f, 1);
    const FrameError g = compareWithReference(gouraud, reference, reference);
    const FrameError p = compareWithReference(phong, reference, reference);
    char line[400];
    std::snprintf(line, sizeof line,
                  "The paper's figure 3 case (front view, light at (0.5, 0, -3) in eye space, untextured, 512x512, no MSAA): "
                  "against the Phong reference, Gouraud's interior is %.1f/255 RMSE and %.0f/255 at worst (PSNR %.1f dB); "
                  "Phong's own is %.2f/255 RMSE (PSNR %.1f dB).\n\n",
                  g.interior.rmse * 255, g.interior.maxAbs * 255, g.interior.psnrDb, p.interior.rmse * 255, p.interior.psnrDb);
    return line;
}

// One model at one setting, over modelAccuracyViews.
struct ModelRow {
    std::string model;
    std::size_t triangles = 0, views = 0;
    Setting setting;
    double drawMs = 0, readbackMs = 0;
    double interiorMaxOwn = 0, interiorPsnrOwnMin = 1e9;  // worst view, against the same formula's reference
    double truthInteriorRmse = 0, truthEdgeRmse = 0, truthRmse = 0;  // medians against the 4x4 ground truth
};

// Each model at each size: the reference (1 sample, per shading and filter) and a 4x4-supersampled
// Phong + bilinear ground truth per view, computed on both cores; then every shading x MSAA x filter on GL.
std::vector<ModelRow> measureModels(const Options& o) {
    std::vector<ModelRow> rows;
    ModelLoadOptions loadOptions;
    loadOptions.decodeImage = textureImageDecoder();
    for (const std::string& file : o.models) {
        const Model model = loadModel(file, loadOptions);
        Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&model});
        for (int size : o.modelSizes) {
            const std::vector<ModelView> views = modelAccuracyViews(model.bounds, size, size);
            auto frameAt = [&](std::size_t v, Shading sh, TextureFilter fi) {
                FrameSpec f = modelAccuracyFrame(model, views[v], size, size);
                f.shading = sh;
                f.filter = fi;
                return f;
            };
            // Two references at a time (two cores; a 4x4 frame at 512 holds about 150 MB of samples).
            auto references = [&](Shading sh, TextureFilter fi, int samples) {
                std::vector<ReferenceFrame> out;
                for (std::size_t v = 0; v < views.size(); v += 2) {
                    std::vector<std::future<ReferenceFrame>> jobs;
                    for (std::size_t w = v; w < std::min(v + 2, views.size()); ++w)
                        jobs.push_back(std::async(std::launch::async, [&model, f = frameAt(w, sh, fi), samples] {
                            return renderReference(model, f, samples);
                        }));
                    for (auto& j : jobs) out.push_back(j.get());
                    std::fprintf(stderr, "\r[%s %d] references %zu/%zu          ", file.c_str(), size, out.size(), views.size());
                }
                return out;
            };
            const std::vector<ReferenceFrame> truth = references(Shading::Phong, TextureFilter::Bilinear, 4);
            for (Shading sh : {Shading::Phong, Shading::Gouraud})
                for (TextureFilter fi : {TextureFilter::Bilinear, TextureFilter::Trilinear}) {
                    const std::vector<ReferenceFrame> own = references(sh, fi, 1);
                    for (int msaa : {0, 4}) {
                        ModelRow row;
                        row.model = std::filesystem::path(file).stem().string();  // "bunny", as GET /models names it
                        row.triangles = model.triangleCount();
                        row.views = views.size();
                        row.setting = {sh, msaa, fi, size};
                        std::fprintf(stderr, "\r[%s %s] rendering                    ", row.model.c_str(), label(row.setting).c_str());
                        std::vector<double> draw, readback, tInterior, tEdge, tAll;
                        for (std::size_t v = 0; v < views.size(); ++v) {
                            FrameSpec f = frameAt(v, sh, fi);
                            f.msaaSamples = msaa;
                            RenderedFrame frame;
                            for (int r = 0; r < o.reps; ++r) {
                                frame = renderer.render(f);
                                draw.push_back(frame.drawMs);
                                readback.push_back(frame.resolveMs + frame.readbackMs);
                            }
                            // Interior by the ground truth's coverage, as for the house.
                            const FrameError mine = compareWithReference(frame.image, own[v], truth[v]);
                            row.interiorMaxOwn = std::max(row.interiorMaxOwn, mine.interior.maxAbs);
                            row.interiorPsnrOwnMin = std::min(row.interiorPsnrOwnMin, mine.interior.psnrDb);
                            const FrameError vsTruth = compareWithReference(frame.image, truth[v], truth[v]);
                            tInterior.push_back(vsTruth.interior.rmse);
                            tEdge.push_back(vsTruth.edge.rmse);
                            tAll.push_back(combinedRmse(vsTruth));
                        }
                        row.drawMs = median(draw);
                        row.readbackMs = median(readback);
                        row.truthInteriorRmse = median(tInterior);
                        row.truthEdgeRmse = median(tEdge);
                        row.truthRmse = median(tAll);
                        rows.push_back(row);
                    }
                }
        }
    }
    return rows;
}

// The models' table (appended to speed_vs_error.md) and speed_vs_error_models.csv.
void writeModelOutputs(const Options& o, const std::vector<ModelRow>& rows, std::ostream& md) {
    if (rows.empty()) return;
    std::ofstream csv(o.out + "/speed_vs_error_models.csv");
    csv << "model,triangles,shading,msaa,filter,size,draw_ms,readback_ms,interior_max_own_255,interior_psnr_own_min_db,"
           "truth_interior_rmse_255,truth_edge_rmse_255,truth_rmse_255,total_ms\n";
    md << "\n## Models\n\n"
       << "Each row: medians over " << rows.front().views << " views of the model (reference/accuracy_views.cpp, "
          "`modelAccuracyViews`: framed by the bounding sphere as a request is, turned, close, far, panned, wide; every "
          "other view with the default specular material in place of the model's own) x "
       << o.reps << " renders. *own ref*: against the reference of the same formula (1 sample), interior pixels (one "
          "surface under the 3x3 neighbourhood: away from silhouettes, seams and depth edges), the worst view. *truth*: "
          "against Phong + bilinear at 4x4 samples per pixel. ms: render, and readback with the MSAA resolve.\n\n"
       << "| model | triangles | setting | render ms | readback ms | own ref max | own ref PSNR dB | truth interior RMSE | "
          "truth edge RMSE | truth RMSE |\n|---|---|---|---|---|---|---|---|---|---|\n";
    char buf[512];
    for (const ModelRow& r : rows) {
        const Setting& s = r.setting;
        csv << r.model << "," << r.triangles << "," << shadingString(s.shading) << "," << s.msaa << "," << filterName(s.filter)
            << "," << s.size << "," << r.drawMs << "," << r.readbackMs << "," << r.interiorMaxOwn * 255 << ","
            << r.interiorPsnrOwnMin << "," << r.truthInteriorRmse * 255 << "," << r.truthEdgeRmse * 255 << ","
            << r.truthRmse * 255 << "," << r.drawMs + r.readbackMs << "\n";
        std::snprintf(buf, sizeof buf, "| %s | %zu | %s | %.2f | %.2f | %.2f | %.1f | %.2f | %.2f | %.2f |\n", r.model.c_str(),
                      r.triangles, label(s).c_str(), r.drawMs, r.readbackMs, r.interiorMaxOwn * 255, r.interiorPsnrOwnMin,
                      r.truthInteriorRmse * 255, r.truthEdgeRmse * 255, r.truthRmse * 255);
        md << buf;
    }
}

void writeOutputs(const Options& o, const std::vector<Row>& rows, const std::string& machine, const std::string& command,
                  std::size_t viewCount, double seconds, const std::string& closeLight,
                  const std::vector<ModelRow>& modelRows) {
    std::filesystem::create_directories(o.out);
    const std::string csvPath = o.out + "/speed_vs_error.csv", mdPath = o.out + "/speed_vs_error.md";
    std::ofstream csv(csvPath);
    csv << "shading,msaa,filter,size,draw_ms,readback_ms";
    for (int l : o.pngLevels) csv << ",encode_ms_l" << l << ",bytes_l" << l;
    csv << ",interior_max_own_255,interior_psnr_own_min_db,interior_rmse_vs_phong_255,truth_interior_rmse_255,"
           "truth_edge_rmse_255,truth_rmse_255,truth_psnr_db,total_ms_l"
        << o.pngLevels.front() << ",pareto\n";

    // The fastest setting for each error level: no faster setting has a lower error.
    const int fastLevel = o.pngLevels.front();
    auto total = [&](const Row& r) { return r.drawMs + r.readbackMs + r.encodeMs.at(fastLevel); };
    std::vector<bool> pareto(rows.size(), true);
    for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t j = 0; j < rows.size(); ++j)
            if (j != i && rows[j].setting.size == rows[i].setting.size && total(rows[j]) <= total(rows[i]) &&
                rows[j].truthRmse < rows[i].truthRmse)
                pareto[i] = false;

    std::ofstream md(mdPath);
    md << "# Speed against error\n\n"
       << "Made by `" << command << "` in " << std::lround(seconds) << " s on " << machine << ".\n\n"
       << "Each row: medians over " << viewCount << " views (reference/accuracy_views.cpp) x " << o.reps
       << " renders. Errors are in 1/255 of full scale.\n\n"
       << "- **own ref**: GL against the double-precision reference of the same formula (same shading and filter, 1 "
          "sample at each pixel center), over interior pixels (fully covered by one face, eroded by one pixel): the "
          "worst pixel of any view, and the lowest PSNR of any view.\n"
       << "- **vs Phong**: Gouraud's interior RMSE against the Phong reference: the highlight per-vertex lighting misses.\n"
       << "- **ground truth**: against Phong + bilinear at 8x8 samples per pixel (4x4 at 1024), the anti-aliased "
          "image: interior RMSE, edge RMSE (the model's silhouette and creases), all pixels' RMSE and PSNR.\n"
       << "- **pareto**: the fastest setting for its error level at its size (no setting of that size is both faster "
          "and closer to the truth); time = render + readback + PNG level "
       << fastLevel << " encode (libdeflate, up filter).\n\n"
       << closeLight;
    md << "| setting | render ms | readback ms |";
    for (int l : o.pngLevels) md << " encode L" << l << " ms | KiB L" << l << " |";
    md << " own ref max | own ref PSNR dB | vs Phong RMSE | truth interior RMSE | truth edge RMSE | truth RMSE | truth PSNR dB | pareto |\n|---|---|---|";
    for (std::size_t i = 0; i < o.pngLevels.size(); ++i) md << "---|---|";
    md << "---|---|---|---|---|---|---|---|\n";

    char buf[512];
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        const Setting& s = r.setting;
        csv << shadingString(s.shading) << "," << s.msaa << "," << filterName(s.filter) << "," << s.size << "," << r.drawMs << ","
            << r.readbackMs;
        for (int l : o.pngLevels) csv << "," << r.encodeMs.at(l) << "," << r.bytes.at(l);
        csv << "," << r.interiorMaxOwn * 255 << "," << r.interiorPsnrOwnMin << "," << r.interiorRmsePhong * 255 << ","
            << r.truthInteriorRmse * 255 << "," << r.truthEdgeRmse * 255 << "," << r.truthRmse * 255 << "," << r.truthPsnr << ","
            << total(r) << "," << (pareto[i] ? 1 : 0) << "\n";
        std::snprintf(buf, sizeof buf, "| %s | %.2f | %.2f |", label(s).c_str(), r.drawMs, r.readbackMs);
        md << buf;
        for (int l : o.pngLevels) {
            std::snprintf(buf, sizeof buf, " %.2f | %.0f |", r.encodeMs.at(l), r.bytes.at(l) / 1024.0);
            md << buf;
        }
        std::snprintf(buf, sizeof buf, " %.2f | %.1f | %s | %.2f | %.2f | %.2f | %.1f | %s |\n", r.interiorMaxOwn * 255,
                      r.interiorPsnrOwnMin, s.shading == Shading::Gouraud ? std::to_string(r.interiorRmsePhong * 255).substr(0, 5).c_str() : "",
                      r.truthInteriorRmse * 255, r.truthEdgeRmse * 255, r.truthRmse * 255, r.truthPsnr, pareto[i] ? "**yes**" : "");
        md << buf;
    }
    md << "\n![time against error](speed_vs_error.png)\n";
    writeModelOutputs(o, modelRows, md);

    // The plot, if gnuplot is installed (bench/accuracy.sh installs it).
    const std::string gp = o.out + "/speed_vs_error.gp";
    std::ofstream plot(gp);
    plot << "set terminal pngcairo size 1000,650 font ',10'\nset output '" << o.out << "/speed_vs_error.png'\n"
         << "set datafile separator ','\nset logscale x\nset xlabel 'render + readback + PNG L" << fastLevel
         << " encode, median ms (log)'\nset ylabel 'RMSE against the 8x8 supersampled ground truth (1/255)'\n"
         << "set title 'glserve: speed against error (" << machine.substr(0, 60) << ")'\nset key outside right\nset grid\n"
         << "plot ";
    const std::size_t timeColumn = 14 + 2 * o.pngLevels.size(), errorColumn = 12 + 2 * o.pngLevels.size();
    for (std::size_t i = 0; i < o.sizes.size(); ++i) {
        const int size = o.sizes[i];
        plot << (i ? ", \\\n     " : "") << "'" << csvPath << "' skip 1 using " << timeColumn << ":($4 == " << size
             << " && strcol(1) eq \"phong\" ? $" << errorColumn << " : 1/0) with points pt 7 ps 1.2 lc " << i + 1 << " title 'Phong "
             << size << "', '' skip 1 using " << timeColumn << ":($4 == " << size << " && strcol(1) eq \"gouraud\" ? $"
             << errorColumn << " : 1/0) with points pt 5 ps 1.2 lc " << i + 1 << " title 'Gouraud " << size << "'";
    }
    plot << ", \\\n     '' skip 1 using " << timeColumn << ":($" << timeColumn + 1 << " == 1 ? $" << errorColumn
         << " : 1/0) with points pt 6 ps 2.6 lw 2 lc rgb 'black' title 'fastest for its error (per size)'";
    // The models (their own CSV): render + readback against the truth RMSE, Phong, one colour each.
    std::vector<std::string> modelNames;
    for (const ModelRow& r : modelRows)
        if (std::find(modelNames.begin(), modelNames.end(), r.model) == modelNames.end()) modelNames.push_back(r.model);
    for (std::size_t i = 0; i < modelNames.size(); ++i)
        plot << ", \\\n     '" << o.out << "/speed_vs_error_models.csv' skip 1 using 14:(strcol(1) eq \"" << modelNames[i]
             << "\" && strcol(3) eq \"phong\" ? $13 : 1/0) with points pt " << 9 + 2 * i << " ps 1.4 lc " << o.sizes.size() + 1 + i
             << " title '" << modelNames[i] << " (Phong, " << o.modelSizes.front() << ", against a 4x4 truth, no encode)'";
    plot << "\n";
    plot.close();
    csv.close();  // gnuplot reads it next
    md.close();
    if (std::system(("command -v gnuplot >/dev/null && gnuplot " + gp).c_str()) != 0)
        std::cerr << "gnuplot not found: wrote " << gp << " without the PNG\n";
    std::cerr << "wrote " << mdPath << ", " << csvPath << ", " << o.out << "/speed_vs_error.png\n";
}

int run(int argc, char** argv) {
    const Options o = parse(argc, argv);
    std::string command = "build/release/bench/glserve-accuracy";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    const auto started = std::chrono::steady_clock::now();
    const Model& mesh = builtinHouse();
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&mesh});
    auto views = accuracyViews();
    if (o.views > 0 && o.views < int(views.size())) views.resize(std::size_t(o.views));

    std::vector<Row> rows;
    const std::vector<Shading> shadings = {Shading::Phong, Shading::Gouraud};
    const std::vector<TextureFilter> filters = {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear};
    for (int size : o.sizes) {
        // References of this size, on both cores while the GL waits.
        const int ss = size >= 1024 ? 4 : 8;
        std::vector<std::future<ReferenceFrame>> truthJobs;
        std::map<std::pair<int, int>, std::vector<std::future<ReferenceFrame>>> ownJobs;
        for (const auto& [name, view] : views) {
            FrameSpec truthFrame = accuracyFrame(view, size, size);
            truthFrame.filter = TextureFilter::Bilinear;
            truthJobs.push_back(std::async(std::launch::async, [&mesh, truthFrame, ss] { return renderReference(mesh, truthFrame, ss); }));
        }
        std::vector<ReferenceFrame> truth;
        for (std::size_t v = 0; v < truthJobs.size(); ++v) {
            std::fprintf(stderr, "\r[size %d] ground truth %zu/%zu          ", size, v + 1, truthJobs.size());
            truth.push_back(truthJobs[v].get());
        }
        std::map<std::pair<int, int>, std::vector<ReferenceFrame>> own;  // (shading, filter) -> per view
        for (Shading sh : shadings)
            for (TextureFilter fi : filters) {
                std::vector<std::future<ReferenceFrame>> jobs;
                for (const auto& [name, view] : views) {
                    FrameSpec f = accuracyFrame(view, size, size);
                    f.shading = sh;
                    f.filter = fi;
                    jobs.push_back(std::async(std::launch::async, [&mesh, f] { return renderReference(mesh, f, 1); }));
                }
                auto& list = own[{int(sh), int(fi)}];
                for (auto& j : jobs) list.push_back(j.get());
                std::fprintf(stderr, "\r[size %d] references %s %s          ", size, std::string(shadingString(sh)).c_str(),
                             filterName(fi).c_str());
            }

        for (Shading sh : shadings)
            for (int msaa : {0, 4})
                for (TextureFilter fi : filters) {
                    Row row;
                    row.setting = {sh, msaa, fi, size};
                    std::fprintf(stderr, "\r[%s] rendering and encoding                    ", label(row.setting).c_str());
                    std::vector<double> draw, readback, interiorRmsePhong, tInterior, tEdge, tAll, tPsnr;
                    std::map<int, std::vector<double>> encode, bytes;
                    for (std::size_t v = 0; v < views.size(); ++v) {
                        FrameSpec f = accuracyFrame(views[v].second, size, size);
                        f.shading = sh;
                        f.msaaSamples = msaa;
                        f.filter = fi;
                        RenderedFrame frame;
                        for (int r = 0; r < o.reps; ++r) {
                            frame = renderer.render(f);
                            draw.push_back(frame.drawMs);
                            readback.push_back(frame.resolveMs + frame.readbackMs);  // as measured before resolve had its own stage
                        }
                        for (int level : o.pngLevels) {
                            const auto t = std::chrono::steady_clock::now();
                            const std::string png = encodePng(frame.image, {level, PngFilter::Up, true});
                            encode[level].push_back(millisecondsSince(t));
                            bytes[level].push_back(double(png.size()));
                        }
                        const FrameError mine = compareWithReference(frame.image, own[{int(sh), int(fi)}][v], truth[v]);
                        row.interiorMaxOwn = std::max(row.interiorMaxOwn, mine.interior.maxAbs);
                        row.interiorPsnrOwnMin = std::min(row.interiorPsnrOwnMin, mine.interior.psnrDb);
                        if (sh == Shading::Gouraud)
                            interiorRmsePhong.push_back(
                                compareWithReference(frame.image, own[{int(Shading::Phong), int(fi)}][v], truth[v]).interior.rmse);
                        const FrameError vsTruth = compareWithReference(frame.image, truth[v], truth[v]);
                        tInterior.push_back(vsTruth.interior.rmse);
                        tEdge.push_back(vsTruth.edge.rmse);
                        tAll.push_back(combinedRmse(vsTruth));
                        tPsnr.push_back(20.0 * std::log10(1.0 / std::max(combinedRmse(vsTruth), 1e-12)));
                    }
                    row.drawMs = median(draw);
                    row.readbackMs = median(readback);
                    for (int level : o.pngLevels) {
                        row.encodeMs[level] = median(encode[level]);
                        row.bytes[level] = median(bytes[level]);
                    }
                    row.interiorRmsePhong = median(interiorRmsePhong);
                    row.truthInteriorRmse = median(tInterior);
                    row.truthEdgeRmse = median(tEdge);
                    row.truthRmse = median(tAll);
                    row.truthPsnr = median(tPsnr);
                    rows.push_back(row);
                }
    }
    const std::string closeLight = closeLightLine(renderer);
    const std::vector<ModelRow> modelRows = measureModels(o);
    std::fprintf(stderr, "\rdone                                                      \n");
    const double seconds = millisecondsSince(started) / 1000.0;
    writeOutputs(o, rows, machineLine(renderer), command, views.size(), seconds, closeLight, modelRows);
    return 0;
}

}  // namespace
}  // namespace glserve

int main(int argc, char** argv) { return glserve::benchMain("glserve-accuracy", glserve::run, argc, argv); }
