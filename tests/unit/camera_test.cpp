#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/camera.h"
#include "model/paper_mesh.h"

namespace glserve {
namespace {

double quatDistance(const Quat& a, const Quat& b) {
    // q and -q are one rotation.
    const double plus = std::abs(a.w - b.w) + std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z);
    const double minus = std::abs(a.w + b.w) + std::abs(a.x + b.x) + std::abs(a.y + b.y) + std::abs(a.z + b.z);
    return std::min(plus, minus);
}

TEST(Camera, MillionSmallDragsStayUnitToOneE12) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> delta(-5.0, 5.0);
    View view;
    for (int i = 0; i < 1'000'000; ++i) view = applyDrag(view, delta(rng), delta(rng));
    EXPECT_NEAR(norm(view.orientation), 1.0, 1e-12);
}

TEST(Camera, DragFollowedByItsReverseReturnsToStart) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> delta(-40.0, 40.0);
    const View start{fromYawPitchRoll({20, -10, 5})};
    // A drag along each axis is undone by the opposite drag.
    const double dx = delta(rng), dy = delta(rng);
    EXPECT_LT(quatDistance(applyDrag(applyDrag(start, dx, 0), -dx, 0).orientation, start.orientation), 1e-12);
    EXPECT_LT(quatDistance(applyDrag(applyDrag(start, 0, dy), 0, -dy).orientation, start.orientation), 1e-12);

    // A long path of mixed drags, walked back in reverse: each (dx, dy) step
    // is Ry(dx/10) Rx(dy/10) applied on the left, so its reverse is the -dx
    // step, then the -dy step.
    std::vector<std::pair<double, double>> path(10'000);
    for (auto& step : path) step = {delta(rng), delta(rng)};
    View view = start;
    for (const auto& [x, y] : path) view = applyDrag(view, x, y);
    EXPECT_GT(quatDistance(view.orientation, start.orientation), 1e-3);  // it did move
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
        view = applyDrag(view, -it->first, 0);
        view = applyDrag(view, 0, -it->second);
    }
    EXPECT_LT(quatDistance(view.orientation, start.orientation), 1e-9);
}

TEST(Camera, DragTurnsByDxOverTenDegreesAboutY) {
    const View turned = applyDrag(View{}, 300.0, 0.0);  // 30 degrees
    const YawPitchRoll a = toYawPitchRoll(turned.orientation);
    EXPECT_NEAR(a.yaw, 30.0, 1e-12);
    EXPECT_NEAR(a.pitch, 0.0, 1e-12);
    // Positive dx moves the front face (+Z) towards +X: the model follows the pointer.
    const glm::dvec3 front = rotationMatrix(turned.orientation) * glm::dvec3(0, 0, 1);
    EXPECT_GT(front.x, 0.4);
}

TEST(Camera, HugeDragIsReducedModulo360) {
    // 1e12 pixels = 1e11 degrees = 277777777 turns and 280 degrees = -80.
    const View v = applyDrag(View{}, 1e12, 0.0);
    EXPECT_NEAR(norm(v.orientation), 1.0, 1e-15);
    EXPECT_NEAR(toYawPitchRoll(v.orientation).yaw, -80.0, 1e-9);
}

TEST(Camera, YawPitchRollRoundTrips) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> angle(-179.0, 179.0), pitch(-89.0, 89.0);
    for (int i = 0; i < 10'000; ++i) {
        const YawPitchRoll in{angle(rng), pitch(rng), angle(rng)};
        const YawPitchRoll out = toYawPitchRoll(fromYawPitchRoll(in));
        ASSERT_NEAR(out.yaw, in.yaw, 1e-9);
        ASSERT_NEAR(out.pitch, in.pitch, 1e-9);
        ASSERT_NEAR(out.roll, in.roll, 1e-9);
    }
}

TEST(Camera, PitchOfExactlyNinetyDegreesIsStable) {
    const Quat q = fromYawPitchRoll({30, 90, 0});
    const YawPitchRoll a = toYawPitchRoll(q);
    EXPECT_NEAR(a.pitch, 90.0, 1e-6);
    EXPECT_LT(quatDistance(fromYawPitchRoll(a), q), 1e-6);
}

TEST(Camera, ZoomIsThePapersStepClampedToTheBoundingSphere) {
    const Bounds& b = builtinHouse().bounds;
    const DistanceRange range = distanceRange(b);
    EXPECT_GT(range.min, b.radius());  // the eye never enters the model
    EXPECT_NEAR(applyZoom(View{}, -0.1, range).distance, 7.9, 1e-12);
    EXPECT_NEAR(applyZoom(View{}, +0.1, range).distance, 8.1, 1e-12);
    EXPECT_DOUBLE_EQ(applyZoom(View{}, -1e6, range).distance, range.min);
    EXPECT_DOUBLE_EQ(applyZoom(View{}, +1e6, range).distance, range.max);
}

TEST(Camera, NearAndFarAreFittedToTheSphereAtEveryDistance) {
    const Bounds& b = builtinHouse().bounds;
    const DistanceRange range = distanceRange(b);
    for (double d : {range.min, 8.0, range.max}) {
        View v;
        v.distance = d;
        const CameraMatrices m = cameraMatrices(v, b, 1.0);
        EXPECT_GT(m.nearPlane, 0.0);
        EXPECT_LE(m.nearPlane, d - b.radius());
        EXPECT_GE(m.farPlane, d + b.radius());
        EXPECT_LT(m.farPlane / m.nearPlane, 1000.0) << "depth precision at distance " << d;
    }
}

TEST(Camera, IdentityShowsTheFrontFaceToTheEye) {
    const Bounds& b = builtinHouse().bounds;
    const CameraMatrices m = cameraMatrices(View{}, b, 1.0);
    const glm::dvec4 frontCenter = m.modelView * glm::dvec4(0, b.center().y, 2, 1);
    EXPECT_NEAR(frontCenter.z, -(8.0 - 2.0), 1e-12);
    EXPECT_NEAR(frontCenter.x, 0.0, 1e-12);
    EXPECT_NEAR(frontCenter.y, 0.0, 1e-12);
    const glm::dvec3 n = m.normalMatrix * glm::dvec3(0, 0, 1);
    EXPECT_NEAR(n.z, 1.0, 1e-12);
}

TEST(Camera, PanMovesTheModelWithThePointer) {
    View v;
    const View panned = applyPan(v, 100, 50, 512);
    const double unitsPerPixel = 2.0 * 8.0 * std::tan(22.5 * 3.14159265358979323846 / 180.0) / 512.0;
    EXPECT_NEAR(panned.offset.x, 100 * unitsPerPixel, 1e-12);
    EXPECT_NEAR(panned.offset.y, -50 * unitsPerPixel, 1e-12);
    EXPECT_EQ(panned.orientation, v.orientation);
}

}  // namespace
}  // namespace glserve
