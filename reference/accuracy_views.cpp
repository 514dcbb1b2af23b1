#include "accuracy_views.h"

#include "model/paper_mesh.h"

namespace glserve {

std::vector<std::pair<std::string, View>> accuracyViews() {
    auto turned = [](double yaw, double pitch, double roll = 0.0, double distance = 8.0) {
        View v;
        v.orientation = fromYawPitchRoll({yaw, pitch, roll});
        v.distance = distance;
        return v;
    };
    std::vector<std::pair<std::string, View>> views = {
        {"front", turned(0, 0)},
        {"yaw30", turned(30, 0)},
        {"yaw-30", turned(-30, 0)},
        {"yaw60-pitch20", turned(60, 20)},
        {"yaw90", turned(90, 0)},
        {"yaw120-pitch15", turned(120, 15)},
        {"back", turned(180, 0)},
        {"yaw-135-pitch30", turned(-135, 30)},
        {"above", turned(0, 60)},
        {"top-down", turned(0, 90)},
        {"below", turned(20, -50)},
        {"ridge-end-on", turned(90, 45)},
        {"roll25", turned(35, 20, 25)},
        {"close-front", turned(10, 10, 0, 4.0)},
        {"close-corner", turned(45, 30, 0, 3.5)},
        {"far", turned(30, 20, 0, 20.0)},
        {"very-far", turned(-40, 25, 0, 60.0)},
        {"grazing-front", turned(85, 0)},
        {"yaw200-pitch-10", turned(200, -10)},
        {"yaw300-pitch40", turned(300, 40)},
    };
    View panned = turned(25, 15);
    panned.offset = {1.2, -0.8};
    views.emplace_back("panned", panned);
    View wide = turned(-20, 10);
    wide.fovDegrees = 80;
    views.emplace_back("wide-fov", wide);
    return views;
}

FrameSpec accuracyFrame(const View& view, int width, int height) {
    FrameSpec f;
    f.width = width;
    f.height = height;
    f.camera = cameraMatrices(view, builtinHouse().bounds, static_cast<double>(width) / height);
    return f;
}

std::vector<ModelView> modelAccuracyViews(const Bounds& bounds, int width, int height) {
    struct Spec {
        const char* name;
        double yaw, pitch, roll, distanceScale, fov;
        glm::dvec2 offset;  // in bounding radii
    };
    const Spec specs[] = {
        {"front", 0, 0, 0, 1, 45, {0, 0}},         {"yaw30", 30, 0, 0, 1, 45, {0, 0}},
        {"yaw-45-pitch20", -45, 20, 0, 1, 45, {0, 0}}, {"yaw90", 90, 0, 0, 1, 45, {0, 0}},
        {"yaw150-pitch-20", 150, -20, 0, 1, 45, {0, 0}}, {"back", 180, 0, 0, 1, 45, {0, 0}},
        {"above", 20, 60, 0, 1, 45, {0, 0}},       {"below", -30, -45, 0, 1, 45, {0, 0}},
        {"roll25", 35, 15, 25, 1, 45, {0, 0}},     {"close", 60, 10, 0, 0.6, 45, {0, 0}},
        {"far", -60, 25, 0, 2.5, 45, {0, 0}},      {"panned", 25, 15, 0, 1, 45, {0.3, -0.2}},
        {"wide-fov", -20, 10, 0, 1, 80, {0, 0}},
    };
    std::vector<ModelView> views;
    for (const Spec& s : specs) {
        View v;
        v.orientation = fromYawPitchRoll({s.yaw, s.pitch, s.roll});
        v.fovDegrees = s.fov;
        v.distance = framingDistance(bounds, s.fov) * s.distanceScale;
        v.offset = s.offset * bounds.radius();
        views.push_back({s.name, clampView(v, bounds, width, height), views.size() % 2 == 1});
    }
    return views;
}

FrameSpec modelAccuracyFrame(const Model& model, const ModelView& view, int width, int height) {
    FrameSpec f;
    f.width = width;
    f.height = height;
    f.camera = cameraMatrices(view.view, model.bounds, static_cast<double>(width) / height);
    f.model = 0;
    if (view.overrideMaterial) f.material = Material{};
    f.lod.level = 0;  // the reference draws every triangle: compare like with like (bench/lod measures the levels)
    return f;
}

}  // namespace glserve
