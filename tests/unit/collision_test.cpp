// The camera's collision with a model (issue 11, item 4): the BVH's distance against hand-computed
// points and a brute-force scan, the sweep's stop, and a sweep of zoom, pan and turns over the engine
// in which the eye never comes within the near distance of the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "codec/image_decode.h"
#include "model/model.h"
#include "testing/shape_gen.h"
#include "model/view_collision.h"
#include "server/render_request.h"

namespace glserve {
namespace {

const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

void expectPoint(const glm::dvec3& actual, const glm::dvec3& expected) {
    EXPECT_NEAR(actual.x, expected.x, 1e-12);
    EXPECT_NEAR(actual.y, expected.y, 1e-12);
    EXPECT_NEAR(actual.z, expected.z, 1e-12);
}

TEST(ClosestPointOnTriangle, EachRegionByHand) {
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    expectPoint(closestPointOnTriangle({0.25, 0.25, 2}, a, b, c), {0.25, 0.25, 0});  // the face, from above
    expectPoint(closestPointOnTriangle({0.25, 0.25, -3}, a, b, c), {0.25, 0.25, 0}); // and from below
    expectPoint(closestPointOnTriangle({-1, -1, 0}, a, b, c), a);
    expectPoint(closestPointOnTriangle({2, -1, 5}, a, b, c), b);
    expectPoint(closestPointOnTriangle({-0.5, 3, 0}, a, b, c), c);
    expectPoint(closestPointOnTriangle({0.5, -1, 3}, a, b, c), {0.5, 0, 0});  // edge ab
    expectPoint(closestPointOnTriangle({1, 1, 0}, a, b, c), {0.5, 0.5, 0});   // edge bc
    expectPoint(closestPointOnTriangle({-2, 0.75, 1}, a, b, c), {0, 0.75, 0}); // edge ca
}

TEST(ClosestPointOnTriangle, DegenerateTrianglesGiveTheirEdgesPointNotNaN) {
    const glm::dvec3 p(1.5, 1, 0);
    expectPoint(closestPointOnTriangle(p, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}), {1.5, 0, 0});  // collinear
    expectPoint(closestPointOnTriangle(p, {3, 3, 3}, {3, 3, 3}, {3, 3, 3}), {3, 3, 3});    // one point
    expectPoint(closestPointOnTriangle(p, {0, 0, 0}, {0, 0, 0}, {4, 0, 0}), {1.5, 0, 0});  // two equal vertices
}

TEST(SurfaceBvh, DistanceEqualsABruteForceScan) {
    const Model sphere = sphereModel(4);  // 5,120 triangles
    const SurfaceBvh bvh = SurfaceBvh::build(sphere);
    ASSERT_EQ(bvh.triangleCount(), 5120u);
    const Primitive& p = sphere.primitives[0];
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coordinate(-2.5, 2.5);
    for (int i = 0; i < 300; ++i) {
        const glm::dvec3 q(coordinate(rng), coordinate(rng), coordinate(rng));
        double brute = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < p.indices.size(); t += 3) {
            const glm::dvec3 c = closestPointOnTriangle(q, p.positions[p.indices[t]], p.positions[p.indices[t + 1]],
                                                        p.positions[p.indices[t + 2]]);
            brute = std::min(brute, glm::length(q - c));
        }
        ASSERT_DOUBLE_EQ(bvh.distance(q), brute) << "at " << q.x << " " << q.y << " " << q.z;
        // A check that shares nothing with the BVH: the faceted sphere lies
        // within its sagitta (under 3e-3 at 4 subdivisions) of the unit sphere.
        EXPECT_NEAR(bvh.distance(q), std::abs(glm::length(q) - 1.0), 3e-3);
    }
}

TEST(SurfaceBvh, AnEmptySurfaceIsInfinitelyFarAndNeverStopsASweep) {
    const SurfaceBvh none;
    EXPECT_TRUE(std::isinf(none.distance({0, 0, 0})));
    EXPECT_EQ(none.sweep({0, 0, 5}, {0, 0, -5}, 0.1), 1.0);
}

TEST(SurfaceBvh, ASweepStopsAtTheClearanceBeforeTheSurface) {
    const SurfaceBvh bvh = SurfaceBvh::build(sphereModel(5));
    const glm::dvec3 from(0.3, 0.2, 5.0), to(0.3, 0.2, -5.0);  // straight through the unit sphere
    const double clearance = 0.01;
    const double t = bvh.sweep(from, to, clearance);
    const glm::dvec3 stop = from + (to - from) * t;
    EXPECT_NEAR(bvh.distance(stop), clearance, clearance * 1e-9);  // the first contact, exactly
    EXPECT_GT(stop.z, 0.9);  // at the near side, not through it
    EXPECT_EQ(bvh.sweep(from, {3, 3, 3}, clearance), 1.0);  // misses the sphere
    // From a contact the point may leave or slide; only a move inward stops at once.
    EXPECT_EQ(bvh.sweep(stop, from, clearance), 1.0);
    EXPECT_EQ(bvh.sweep(stop, stop + glm::dvec3(0, 0, -0.5), clearance), 0.0);
}

TEST(ViewCollision, ZoomStopsAtTheNearDistanceOfAClosedSphere) {
    Model sphere = sphereModel(5);
    sphere.surface = SurfaceBvh::build(sphere);
    RenderRequest r;
    r.change.zoom = -1e6;  // as far in as the client can ask
    const View v = resultingView(r, sphere);
    const double clearance = sphere.surface.distance(eyePosition(v, sphere.bounds));
    EXPECT_NEAR(clearance, nearDistance(sphere.bounds), nearDistance(sphere.bounds) * 1e-9);
    EXPECT_GT(v.distance, 0.99);  // outside the unit sphere, inside its bounding sphere (radius sqrt 3)
    EXPECT_LT(v.distance, 1.01);
    // A view a client sends with the eye at the centre is pulled out the same way.
    RenderRequest inside;
    inside.view.distance = 0.0;
    inside.distanceGiven = true;
    EXPECT_NEAR(resultingView(inside, sphere).distance, v.distance, 1e-6);
    // Without a surface the bounding sphere stops the eye, as the house's does.
    Model bare = sphere;
    bare.surface = {};
    EXPECT_DOUBLE_EQ(resultingView(r, bare).distance, distanceRange(sphere.bounds).min);
}

TEST(ViewCollision, ThePlaneFollowsTheSurfaceSoNothingInTheFrustumIsCut) {
    const Bounds b{{-1, -1, -1}, {1, 1, 1}};
    View v;
    v.distance = 1.001;
    const CameraMatrices m = cameraMatrices(v, b, 1.0, 1e-3);
    // The frustum's corner ray at 45 degrees, aspect 1: cos = 1 / sqrt(1 + 2 tan^2(22.5)).
    const double cosCorner = 1.0 / std::sqrt(1.0 + 2.0 * std::pow(std::tan(M_PI / 8), 2));
    EXPECT_LE(m.nearPlane, 1e-3 * cosCorner);
    EXPECT_GE(m.nearPlane, 0.98e-3 * cosCorner);
    // A wider frame has a wider corner: aspect 2, cos = 1 / sqrt(1 + tan^2(22.5) (1 + 4)).
    const double wide = 1.0 / std::sqrt(1.0 + 5.0 * std::pow(std::tan(M_PI / 8), 2));
    const double wideNear = cameraMatrices(v, b, 2.0, 1e-3).nearPlane;
    EXPECT_LE(wideNear, 1e-3 * wide);
    EXPECT_GE(wideNear, 0.98e-3 * wide);
    // Far from the model the bounding sphere's plane is the nearer bound, as before.
    v.distance = 8.0;
    EXPECT_DOUBLE_EQ(cameraMatrices(v, b, 1.0, 6.0).nearPlane, 8.0 - std::sqrt(3.0) * 1.01);
}

// A wall along the view axis: the plate x = 0 (y, z in [-1, 1]) and a speck
// at x = 1 that stretches the bounds (centre (0.5, 0, 0), radius 1.5).
Model wallModel() {
    Model m;
    Primitive p;
    p.positions = {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}, {1, 0, 0}, {1, 0.001f, 0}, {1, 0, 0.001f}};
    p.normals.assign(p.positions.size(), {1, 0, 0});
    p.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6};
    m.primitives.push_back(p);
    m.materials.emplace_back();
    m.bounds = {{0, -1, -1}, {1, 1, 1}};
    m.surface = SurfaceBvh::build(m);
    return m;
}

RenderRequest from(const View& v) {
    RenderRequest r;
    r.view = v;
    r.distanceGiven = true;
    return r;
}

// The review's cases: a pan into a wall parallel to the axis stops at it
// and keeps its distance (the settle after it must not throw the eye back
// along the wall); from there it slides along the wall and leaves it freely.
TEST(ViewCollision, APanIntoAWallAlongTheAxisStopsThereThenSlidesAndLeaves) {
    const Model wall = wallModel();
    const double near = nearDistance(wall.bounds);
    View start;
    start.distance = 0.5;
    start.offset = {0.3, 0.0};  // the eye at (0.2, 0, 0.5)
    ASSERT_NEAR(eyePosition(start, wall.bounds).x, 0.2, 1e-12);
    RenderRequest r = from(start);
    r.change.panDx = 400;  // 0.32 to the left: through the wall unless stopped
    const View stopped = resultingView(r, wall);
    EXPECT_EQ(stopped.distance, 0.5);
    EXPECT_NEAR(eyePosition(stopped, wall.bounds).x, near * (1 + 1e-4), near * 1e-9);
    EXPECT_EQ(resultingView(from(stopped), wall), stopped);  // X-View settles to itself
    RenderRequest along = from(stopped);
    along.change.panDy = 100;
    const View slid = resultingView(along, wall);
    EXPECT_NEAR(eyePosition(slid, wall.bounds).y, eyePosition(stopped, wall.bounds).y + 100 * 2 * 0.5 * std::tan(M_PI / 8) / 512, 1e-12);
    EXPECT_NEAR(eyePosition(slid, wall.bounds).x, eyePosition(stopped, wall.bounds).x, 1e-12);
    RenderRequest away = from(stopped);
    away.change.panDx = -200;
    EXPECT_GT(eyePosition(resultingView(away, wall), wall.bounds).x, 0.15);
}

// A zoom that runs along a surface just outside the near distance reaches
// the distance asked (conservative advancement used to stop short here).
TEST(ViewCollision, AZoomAlongAWallJustOutsideTheNearDistanceReachesItsDistance) {
    const Model wall = wallModel();
    const double near = nearDistance(wall.bounds);
    for (double gap : {1.02, 1.3, 2.0, 4.0}) {
        View v;
        v.distance = 0.2;
        v.offset = {0.5 - gap * near, 0.0};  // the eye gap * near from the wall
        EXPECT_EQ(resultingView(from(v), wall).distance, 0.2) << "gap " << gap;
    }
}

// Settled at the surface, a view sent back gives the same view (the same
// bytes), and the frame's near plane comes from the surface, not the centre.
TEST(ViewCollision, AViewAtTheSurfaceIsAFixedPointAndItsNearPlaneFollowsTheSurface) {
    Model sphere = sphereModel(5);
    sphere.surface = SurfaceBvh::build(sphere);
    RenderRequest r;
    r.change.zoom = -1e6;
    const View v = resultingView(r, sphere);
    EXPECT_EQ(resultingView(from(v), sphere), v);
    const double s = sphere.surface.distance(eyePosition(v, sphere.bounds));
    const double cosCorner = 1.0 / std::sqrt(1.0 + 2.0 * std::pow(std::tan(M_PI / 8), 2));
    const double withSurface = frameSpecFor(r, v, sphere, 0).camera.nearPlane;
    EXPECT_LT(withSurface, s * cosCorner);
    EXPECT_GT(withSurface, 0.95 * s * cosCorner);
    Model bare = sphere;
    bare.surface = {};
    EXPECT_LT(frameSpecFor(r, v, bare, 0).camera.nearPlane, 0.7 * withSurface);  // the centre's rule: 1e-3 of it
}

// Whether the segment from o to o + d (0 < s <= 1) crosses triangle (a, b, c):
// Moller-Trumbore, written here so the check shares nothing with the BVH.
bool segmentCrosses(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 e1 = b - a, e2 = c - a, h = glm::cross(d, e2);
    const double det = glm::dot(e1, h);
    if (std::abs(det) < 1e-300) return false;
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, h) / det;
    if (u < 0.0 || u > 1.0) return false;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    if (v < 0.0 || u + v > 1.0) return false;
    const double t = glm::dot(e2, q) / det;
    return t > 0.0 && t <= 1.0;
}

// The test: zoom, pan and turns swept over the engine, each request
// starting from the view the one before returned (as the page does). After
// each, by a scan of every triangle: the eye is at least the near distance
// from the surface, and the eye is not inside the model: the line from it
// back along its axis, out of the bounding sphere, crosses no triangle (the
// engine's parts are not closed, so no inside test by parity applies). The
// close-up views come inside the bounding sphere.
TEST(ViewCollision, NoSweepOfZoomPanAndTurnsPutsTheEyeInsideTheEngine) {
    if (!std::filesystem::exists(kEngine)) GTEST_FAIL() << kEngine << " is missing: scripts/setup.sh installs assimp-testmodels";
    ModelLoadOptions options;
    options.buildLod = false;
    const Model engine = loadModel(kEngine, options);
    ASSERT_FALSE(engine.surface.empty());
    const double radius = engine.bounds.radius(), near = nearDistance(engine.bounds);
    auto wayOutIsClear = [&](const View& v) {
        const glm::dvec3 eye = eyePosition(v, engine.bounds);
        const glm::dvec3 back = glm::transpose(rotationMatrix(v.orientation)) * glm::dvec3(0, 0, 1) * (2.2 * radius);
        for (const Primitive& p : engine.primitives)
            for (std::size_t t = 0; t < p.indices.size(); t += 3)
                if (segmentCrosses(eye, back, p.positions[p.indices[t]], p.positions[p.indices[t + 1]],
                                   p.positions[p.indices[t + 2]]))
                    return false;
        return true;
    };
    auto bruteDistance = [&](const glm::dvec3& q) {
        double best = std::numeric_limits<double>::infinity();
        for (const Primitive& p : engine.primitives)
            for (std::size_t t = 0; t < p.indices.size(); t += 3)
                best = std::min(best, glm::length(q - closestPointOnTriangle(q, p.positions[p.indices[t]],
                                                                              p.positions[p.indices[t + 1]],
                                                                              p.positions[p.indices[t + 2]])));
        return best;
    };
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> pixels(-150, 150), zoom(-1.2, 0.1);
    int checked = 0, insideTheSphere = 0;
    double closest = std::numeric_limits<double>::infinity();
    for (int path = 0; path < 12; ++path) {
        RenderRequest r;
        View view = resultingView(r, engine);
        for (int step = 0; step < 18; ++step) {
            r = RenderRequest{};
            r.view = view;
            r.distanceGiven = true;
            switch (step % 3) {
            case 0: r.change.zoom = zoom(rng) * radius; break;
            case 1: r.change.panDx = pixels(rng), r.change.panDy = pixels(rng); break;
            default: r.change.rotateDx = pixels(rng), r.change.rotateDy = pixels(rng); break;
            }
            view = resultingView(r, engine);
            const double d = bruteDistance(eyePosition(view, engine.bounds));
            ASSERT_GE(d, near * (1.0 - 1e-6)) << "path " << path << " step " << step << ": the eye is " << d
                                              << " from the surface; near distance " << near;
            ASSERT_TRUE(wayOutIsClear(view)) << "path " << path << " step " << step << ": the eye is inside the engine";
            closest = std::min(closest, d);
            insideTheSphere += glm::length(eyePosition(view, engine.bounds) - engine.bounds.center()) < radius;
            ++checked;
        }
    }
    std::printf("engine sweep: %d views checked, %d inside the bounding sphere, closest eye %.3g (near distance %.3g, radius %.3g)\n",
                checked, insideTheSphere, closest, near, radius);
    EXPECT_GT(insideTheSphere, checked / 4);  // close to its details, not held off by the bounding sphere
    EXPECT_LT(closest, near * 1.01);          // and some zooms stopped at the surface
}

}  // namespace
}  // namespace glserve
