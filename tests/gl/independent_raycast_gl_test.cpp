// An expected frame that shares NOTHING with the code under test.
//
// The reference renderer (reference/) uses the GL path's camera matrices, mesh and a line-for-line copy
// of its lighting, so a mistake in any of those is made twice and never seen. Here the expected side
// has its own everything: the house's six faces written out below from the paper's description
// (checked against assets/house.json), its own double-precision model-view and projection from
// The conventions of docs/architecture.md, a ray cast through every pixel center, its own Phong with two-sided lighting.
// Nothing from model/ or reference/ is used for it. The GL frame comes through the server's public
// path: a JSON request -> parseRenderRequest -> resultingView -> frameSpecFor -> Renderer::render.
//
// Compared: interior pixels (the 3x3 neighbourhood hits the same face in the ray cast) within 1/255
// per channel (GL rounds to 8 bits: 0.5/255, plus float lighting), and background pixels (the 3x3
// neighbourhood misses the house) exactly the background. Silhouettes and creases are not compared:
// which side a pixel on them falls depends on rasterizer snapping, not on the shading.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "renderer/renderer.h"
#include "server/api_json.h"
#include "server/render_request.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

// ---- The expected side: plain double arrays, no glm, nothing shared. ----

using Vec3 = std::array<double, 3>;

Vec3 add(Vec3 a, Vec3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(Vec3 a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 mul(Vec3 a, Vec3 b) { return {a[0] * b[0], a[1] * b[1], a[2] * b[2]}; }
double dot(Vec3 a, Vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(Vec3 a, Vec3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
Vec3 unit(Vec3 a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

// The house, from the paper: front and back pentagons at z = +2 and -2 with corners (-1, -1), (1, -1),
// (1, 1), (0, 2), (-1, 1) in x, y (assets/house.json puts the eaves at y = 1, the ridge at y = 2 and
// the open bottom at y = -1), walls at x = +1 and -1, two roof slopes meeting at the ridge y = 2,
// no floor. Corners counter-clockwise seen from outside; outward normals.
struct Face {
    std::vector<Vec3> corners;
    Vec3 normal;
};

std::vector<Face> houseFaces() {
    const double h = std::sqrt(0.5);
    return {
        {{{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {0, 2, 2}, {-1, 1, 2}}, {0, 0, 1}},        // front
        {{{1, -1, -2}, {-1, -1, -2}, {-1, 1, -2}, {0, 2, -2}, {1, 1, -2}}, {0, 0, -1}},  // back
        {{{1, -1, 2}, {1, -1, -2}, {1, 1, -2}, {1, 1, 2}}, {1, 0, 0}},                   // right wall
        {{{-1, -1, -2}, {-1, -1, 2}, {-1, 1, 2}, {-1, 1, -2}}, {-1, 0, 0}},              // left wall
        {{{1, 1, 2}, {1, 1, -2}, {0, 2, -2}, {0, 2, 2}}, {h, h, 0}},                     // right roof
        {{{-1, 1, -2}, {-1, 1, 2}, {0, 2, 2}, {0, 2, -2}}, {-h, h, 0}},                  // left roof
    };
}

// Row-major 3x3.
using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 matmul(const Mat3& a, const Mat3& b) {
    Mat3 m{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) m[i][j] += a[i][k] * b[k][j];
    return m;
}

Vec3 apply(const Mat3& m, Vec3 v) { return {dot(m[0], v), dot(m[1], v), dot(m[2], v)}; }

// docs/architecture.md: rotate = Ry(yaw) * Rx(pitch) * Rz(roll), degrees, right-handed, acting on column vectors.
Mat3 rotation(double yawDeg, double pitchDeg, double rollDeg) {
    const double k = 3.14159265358979323846 / 180.0;
    const double cy = std::cos(yawDeg * k), sy = std::sin(yawDeg * k);
    const double cp = std::cos(pitchDeg * k), sp = std::sin(pitchDeg * k);
    const double cr = std::cos(rollDeg * k), sr = std::sin(rollDeg * k);
    const Mat3 ry{{{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}}};
    const Mat3 rx{{{1, 0, 0}, {0, cp, -sp}, {0, sp, cp}}};
    const Mat3 rz{{{cr, -sr, 0}, {sr, cr, 0}, {0, 0, 1}}};
    return matmul(matmul(ry, rx), rz);
}

struct Scene {
    int width = 160, height = 120;
    double yaw = 0, pitch = 0, roll = 0, distance = 8, fov = 45;
    Vec3 lightPosition{0, 0, 2}, ia{0.2, 0.2, 0.2}, id{0.8, 0.8, 0.8}, is{1, 1, 1};
    Vec3 ka{1, 1, 1}, kd{1, 1, 1}, ks{1, 1, 1};
    double shininess = 32;
    Vec3 background{0.1, 0.1, 0.15};
};

// The request that asks GL for the same scene, as a client would send it.
std::string requestJson(const Scene& s) {
    auto vec = [](Vec3 v) {
        char b[128];
        std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v[0], v[1], v[2]);
        return std::string(b);
    };
    char view[256];
    std::snprintf(view, sizeof view, R"({"yaw": %.17g, "pitch": %.17g, "roll": %.17g, "distance": %.17g, "fov": %.17g})",
                  s.yaw, s.pitch, s.roll, s.distance, s.fov);
    return R"({"width": )" + std::to_string(s.width) + R"(, "height": )" + std::to_string(s.height) + R"(, "view": )" +
           view + R"(, "light": {"position": )" + vec(s.lightPosition) + R"(, "ambient": )" + vec(s.ia) +
           R"(, "diffuse": )" + vec(s.id) + R"(, "specular": )" + vec(s.is) + R"(}, "material": {"ambient": )" +
           vec(s.ka) + R"(, "diffuse": )" + vec(s.kd) + R"(, "specular": )" + vec(s.ks) + R"(, "shininess": )" +
           std::to_string(s.shininess) + R"(}, "texture": "none", "shading": "phong", "msaa": 0, "background": )" +
           vec(s.background) + "}";
}

struct Cast {
    int width = 0, height = 0;
    std::vector<int> face;         // per pixel, rows top to bottom; -1: the ray misses the house
    std::vector<bool> insideSeen;  // the face is seen from behind (through the open bottom)
    std::vector<Vec3> color;
};

// DESIGN's Phong: Ia*Ka + Id*Kd*max(N.L, 0) + Is*Ks*max(R.V, 0)^n, specular only where N.L > 0,
// L = normalize(light - p), V = normalize(-p), R = reflect(-L, N) = 2 (N.L) N - L; x^0 = 1; clamp to [0, 1].
Vec3 phong(const Scene& s, Vec3 p, Vec3 n) {
    const Vec3 l = unit(sub(s.lightPosition, p));
    const Vec3 v = unit(scale(p, -1.0));
    const double nl = dot(n, l);
    Vec3 c = mul(s.ia, s.ka);
    if (nl > 0) {
        c = add(c, scale(mul(s.id, s.kd), nl));
        const Vec3 r = sub(scale(n, 2.0 * nl), l);
        const double rv = dot(r, v);
        const double w = s.shininess == 0 ? 1.0 : (rv > 0 ? std::pow(rv, s.shininess) : 0.0);
        c = add(c, scale(mul(s.is, s.ks), w));
    }
    for (double& x : c) x = std::clamp(x, 0.0, 1.0);
    return c;
}

Cast rayCast(const Scene& s) {
    // p_eye = translate(0, 0, -distance) * R * (p - center); center = the bounding box's middle:
    // x -1..1, y -1..2, z -2..2 -> (0, 0.5, 0). Normals turn by R alone (a rotation: its own inverse-transpose).
    const Mat3 r = rotation(s.yaw, s.pitch, s.roll);
    const Vec3 center{0, 0.5, 0};
    struct EyeFace {
        std::vector<Vec3> corners;
        Vec3 normal;
        double offset;  // plane: dot(normal, p) = offset
    };
    std::vector<EyeFace> faces;
    for (const Face& f : houseFaces()) {
        EyeFace e;
        for (const Vec3& c : f.corners) e.corners.push_back(add(apply(r, sub(c, center)), {0, 0, -s.distance}));
        e.normal = apply(r, f.normal);
        e.offset = dot(e.normal, e.corners[0]);
        faces.push_back(e);
    }
    // Perspective: x_ndc = (f / aspect) x / -z, y_ndc = f y / -z, f = 1 / tan(fov / 2). The ray through
    // NDC (x, y) from the eye at the origin is (x aspect / f, y / f, -1).
    const double f = 1.0 / std::tan(s.fov * 3.14159265358979323846 / 360.0);
    const double aspect = double(s.width) / s.height;
    Cast out;
    out.width = s.width;
    out.height = s.height;
    const std::size_t n = std::size_t(s.width) * s.height;
    out.face.assign(n, -1);
    out.insideSeen.assign(n, false);
    out.color.assign(n, s.background);
    for (int row = 0; row < s.height; ++row)
        for (int px = 0; px < s.width; ++px) {
            // Pixel centers; image row 0 is the top, GL's window y grows upwards.
            const double xn = 2.0 * (px + 0.5) / s.width - 1.0;
            const double yn = 2.0 * (s.height - row - 0.5) / s.height - 1.0;
            const Vec3 d{xn * aspect / f, yn / f, -1.0};
            double best = INFINITY;
            int bestFace = -1;
            for (std::size_t i = 0; i < faces.size(); ++i) {
                const EyeFace& e = faces[i];
                const double dn = dot(e.normal, d);
                if (dn == 0) continue;
                const double t = e.offset / dn;
                if (!(t > 0) || t >= best) continue;
                const Vec3 p = scale(d, t);
                // Inside a convex polygon, counter-clockwise about its normal: left of every edge.
                bool inside = true;
                for (std::size_t k = 0; k < e.corners.size() && inside; ++k) {
                    const Vec3& a = e.corners[k];
                    const Vec3& b = e.corners[(k + 1) % e.corners.size()];
                    inside = dot(cross(sub(b, a), sub(p, a)), e.normal) >= 0;
                }
                if (inside) {
                    best = t;
                    bestFace = int(i);
                }
            }
            if (bestFace < 0) continue;
            const std::size_t idx = std::size_t(row) * s.width + px;
            const Vec3 p = scale(d, best);
            Vec3 normal = faces[bestFace].normal;
            // Two-sided: seen from behind (the normal points away from the eye), turn it to the viewer.
            const bool behind = dot(normal, p) > 0;
            if (behind) normal = scale(normal, -1.0);
            out.face[idx] = bestFace;
            out.insideSeen[idx] = behind;
            out.color[idx] = phong(s, p, normal);
        }
    return out;
}

// ---- The test. ----

class IndependentRaycastGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { renderer_ = std::make_unique<Renderer>(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{&builtinHouse()}); }
    static void TearDownTestSuite() { renderer_.reset(); }

    // GL's frame for the scene, through the public request path the server takes.
    static Image renderThroughTheApi(const Scene& s) {
        const RenderRequest request = parseRenderRequest(requestJson(s), RequestPolicy{});
        const View view = resultingView(request, builtinHouse());
        return renderer_->render(frameSpecFor(request, view, builtinHouse(), 0)).image;
    }

    static inline std::unique_ptr<Renderer> renderer_;
};

struct NamedScene {
    std::string name;
    Scene scene;
};

std::vector<NamedScene> scenes() {
    std::vector<NamedScene> out;
    auto view = [&](std::string name, double yaw, double pitch, double roll = 0, double distance = 8) {
        Scene s;
        s.yaw = yaw, s.pitch = pitch, s.roll = roll, s.distance = distance;
        out.push_back({std::move(name), s});
        return &out.back().scene;
    };
    view("front", 0, 0);
    view("yaw35-pitch20", 35, 20);
    // Channels kept apart, shininess 5, roll.
    Scene* s = view("yaw-60-pitch10-roll15", -60, 10, 15);
    s->ka = {1, 0.5, 0.25}, s->kd = {0.3, 0.9, 0.6}, s->ks = {0.8, 0.4, 1.0}, s->shininess = 5;
    // From behind; yaw 150 after pitch 30 tips the open bottom towards the eye. The light off to one side.
    s = view("yaw150-pitch30-back", 150, 30);
    s->lightPosition = {3, 4, 1};
    // A light close to the front face: a per-fragment highlight between the vertices, shininess 100.
    s = view("front-close-light", 10, 5);
    s->lightPosition = {0.3, 0.2, -4.5}, s->shininess = 100;
    // From below, through the open bottom: the inside faces, lit two-sided. (Yaw turns after pitch about
    // the eye's Y, so a yaw near 180 would turn the bottom away again: keep |yaw| small.)
    view("below-yaw20-pitch-50", 20, -50);
    // Shininess 0: x^0 = 1 wherever N.L > 0; Id and Is lowered so that 0.2 + 0.5 N.L + 0.3 stays below the clamp.
    s = view("below-yaw-30-pitch-70-close", -30, -70, 0, 6);
    s->shininess = 0, s->id = {0.5, 0.5, 0.5}, s->is = {0.3, 0.3, 0.3};
    s = view("below-straight-up-pitch-85", 30, -85);
    s->lightPosition = {0, 0, 0};
    return out;
}

TEST_F(IndependentRaycastGLTest, InteriorPixelsMatchAnOwnRayCastWithinOneLevel) {
    for (const auto& [name, scene] : scenes()) {
        SCOPED_TRACE(name);
        const Cast cast = rayCast(scene);
        const Image gl = renderThroughTheApi(scene);
        ASSERT_EQ(gl.width, scene.width);
        ASSERT_EQ(gl.height, scene.height);
        std::vector<glm::dvec3> colors;  // only to write the expected PNG on a failure
        for (const Vec3& c : cast.color) colors.emplace_back(c[0], c[1], c[2]);
        const Image expected = test_support::imageFromColors(cast.width, cast.height, colors);

        const int w = cast.width, h = cast.height;
        std::vector<bool> interior(std::size_t(w) * h, false), background(interior.size(), false);
        for (int y = 1; y + 1 < h; ++y)
            for (int x = 1; x + 1 < w; ++x) {
                const int face = cast.face[std::size_t(y) * w + x];
                bool same = true;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) same = same && cast.face[std::size_t(y + dy) * w + x + dx] == face;
                (face >= 0 ? interior : background)[std::size_t(y) * w + x] = same;
            }
        const test_support::ImageFailureDump dump(name, gl, expected, interior);

        int compared = 0, inside = 0, off = 0, backgroundOff = 0;
        double worst = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = std::size_t(y) * w + x;
                if (background[i]) {
                    for (int c = 0; c < 3; ++c)
                        backgroundOff += std::abs(gl.at(x, y)[c] - std::lround(scene.background[c] * 255)) > 1;
                }
                if (!interior[i]) continue;
                ++compared;
                inside += cast.insideSeen[i];
                double e = 0;
                for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(gl.at(x, y)[c] / 255.0 - cast.color[i][c]));
                worst = std::max(worst, e);
                off += e > 1.0 / 255 + 1e-9;
            }
        std::printf("%-30s %5d interior px (%4d seen from inside), worst %.3f/255\n", name.c_str(), compared, inside,
                    worst * 255);
        EXPECT_GT(compared, 1000);
        if (name.starts_with("below")) {
            EXPECT_GT(inside, 200) << "the view must show the inside faces";
        }
        EXPECT_EQ(off, 0) << "interior pixels off by more than 1/255; worst " << worst * 255 << "/255";
        EXPECT_EQ(backgroundOff, 0) << "GL drew where the ray cast sees only background";
    }
}

}  // namespace
}  // namespace glserve
