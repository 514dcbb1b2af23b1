#include "accuracy_views.h"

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

}  // namespace glserve
