// The reference renderer on a one-triangle scene whose pixels are known by hand, and on models (ModelReference.*).
// Camera: model-view = identity, projection = identity, so clip = (x, y, z, 1), NDC = eye = model
// coordinates, and on an 8x8 frame window x = (ndc.x + 1) * 0.5 * 8 = 4 (ndc.x + 1) (same for y, y up).
// The triangle's window corners are chosen on pixel centers so that the fill rule decides:
//   A = (0.5, 0.5), B = (6.5, 0.5), C = (0.5, 6.5)   (NDC: ndc = window / 4 - 1 -> -0.875 and 0.625),
// counter-clockwise (cross(B - A, C - A) = 6 * 6 = 36 > 0), at eye z = -0.5.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>

#include "model/paper_mesh.h"
#include "reference/accuracy_views.h"
#include "reference/reference_renderer.h"

namespace glserve {
namespace {

constexpr int kSize = 8;

// One double-sided primitive of these corners (position, normal, texture coordinate) and triangles.
Model triangles(const std::vector<std::array<glm::dvec3, 3>>& corners, std::vector<std::uint32_t> indices) {
    Model m;
    Primitive& p = m.primitives.emplace_back();
    for (const auto& [position, normal, uv] : corners) {
        p.positions.emplace_back(position);
        p.normals.emplace_back(normal);
        p.texCoords.emplace_back(glm::dvec2(uv));
        if (p.positions.size() == 1) m.bounds = {position, position};
        m.bounds.min = glm::min(m.bounds.min, position);
        m.bounds.max = glm::max(m.bounds.max, position);
    }
    p.indices = std::move(indices);
    m.materials.push_back(PhongMaterial{});
    return m;
}

Model oneTriangle(bool clockwise, glm::dvec3 normal) {
    const glm::dvec3 a(-0.875, -0.875, -0.5), b(0.625, -0.875, -0.5), c(-0.875, 0.625, -0.5);
    return triangles({{a, normal, {0, 0, 0}}, {b, normal, {1, 0, 0}}, {c, normal, {0, 1, 0}}},
                     clockwise ? std::vector<std::uint32_t>{0, 2, 1} : std::vector<std::uint32_t>{0, 1, 2});
}

FrameSpec identityFrame() {
    FrameSpec f;
    f.width = f.height = kSize;
    f.camera.modelView = glm::dmat4(1.0);
    f.camera.projection = glm::dmat4(1.0);
    f.camera.normalMatrix = glm::dmat3(1.0);
    f.texture = TextureName::None;  // white
    f.background = {0.25, 0.5, 0.75};
    // The light straight above the center of pixel (1, 1) (window y up): NDC (1.5/4 - 1) = -0.625.
    f.light.position = {-0.625, -0.625, 1.5};
    f.light.ambient = glm::dvec3(0.1);
    f.light.diffuse = glm::dvec3(0.5);
    f.light.specular = glm::dvec3(0.3);
    f.material = Material{};
    f.material->shininess = 1;
    return f;
}

// Pixel (px, py) with py counted from the bottom as in GL's window coordinates; ReferenceFrame rows run top down.
std::size_t index(int px, int py) { return static_cast<std::size_t>(kSize - 1 - py) * kSize + px; }

TEST(ReferenceRenderer, CoversThePixelCentersTheTopLeftRuleGivesIt) {
    // A pixel (px, py) is covered when its center (px + 0.5, py + 0.5) is inside, or on an edge it owns:
    //   left edge C->A (x = 0.5, going down): owned -> px = 0 is in;
    //   bottom edge A->B (y = 0.5): not owned -> py = 0 is out;
    //   hypotenuse B->C (x + y = 7, going up-left: a right edge): not owned -> px + py + 1 < 7, px + py <= 5.
    // So py = 1..5 with px = 0..5-py: 5 + 4 + 3 + 2 + 1 = 15 pixels.
    const ReferenceFrame r = renderReference(oneTriangle(false, {0, 0, 1}), identityFrame());
    int covered = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            const bool expected = py >= 1 && px + py <= 5;
            const bool actual = r.coverage[index(px, py)] == 1.0;
            covered += actual;
            EXPECT_EQ(actual, expected) << "pixel " << px << "," << py;
            if (!expected) {
                EXPECT_EQ(r.color[index(px, py)], glm::dvec3(0.25, 0.5, 0.75)) << px << "," << py;
            }
        }
    EXPECT_EQ(covered, 15);
}

TEST(ReferenceRenderer, PixelColorIsThePhongFormulaAtItsCenter) {
    // Pixel (1, 1): center window (1.5, 1.5) -> NDC -0.625 -> eye p = (-0.625, -0.625, -0.5). N = (0, 0, 1).
    // light (-0.625, -0.625, 1.5): L = (0, 0, 2)/2 = (0, 0, 1), N.L = 1.
    // V = -p/|p| = (0.625, 0.625, 0.5)/sqrt(0.390625 + 0.390625 + 0.25) = (...)/1.0155048, V.z = 0.4923660.
    // R = reflect(-L, N) = (0, 0, 1); R.V = 0.4923660; n = 1.
    // color = 0.1*1 + 0.5*1*1 + 0.3*1*0.4923660 = 0.7477098, texture white, no clamp needed.
    const ReferenceFrame r = renderReference(oneTriangle(false, {0, 0, 1}), identityFrame());
    const glm::dvec3 c = r.color[index(1, 1)];
    EXPECT_NEAR(c.r, 0.7477098, 1e-6);
    EXPECT_NEAR(c.g, 0.7477098, 1e-6);
    EXPECT_NEAR(c.b, 0.7477098, 1e-6);
}

TEST(ReferenceRenderer, BackFaceIsLitWithItsNormalTurnedToTheViewer) {
    // The same triangle wound clockwise (seen from behind) with its outward normal (0, 0, -1) pointing
    // away from the eye: two-sided lighting turns it to (0, 0, 1), so pixel (1, 1) gets the same 0.7477098.
    // Coverage is the same 15 pixels: the left edge is still the one owned.
    const ReferenceFrame r = renderReference(oneTriangle(true, {0, 0, -1}), identityFrame());
    const glm::dvec3 c = r.color[index(1, 1)];
    EXPECT_NEAR(c.r, 0.7477098, 1e-6);
    int covered = 0;
    for (double v : r.coverage) covered += v == 1.0;
    EXPECT_EQ(covered, 15);
}

TEST(ReferenceRenderer, ColorIsClampedToZeroOne) {
    // Ambient only (Id = Is = 0), Ia = (1.5, -0.5, 0.25), Ka = 1: unclamped (1.5, -0.5, 0.25) -> (1, 0, 0.25).
    FrameSpec f = identityFrame();
    f.light.ambient = {1.5, -0.5, 0.25};
    f.light.diffuse = glm::dvec3(0.0);
    f.light.specular = glm::dvec3(0.0);
    const ReferenceFrame r = renderReference(oneTriangle(false, {0, 0, 1}), f);
    EXPECT_EQ(r.color[index(2, 2)], glm::dvec3(1.0, 0.0, 0.25));
}

TEST(ReferenceRenderer, SupersamplingCountsTheCoveredShareOfAnEdgePixel) {
    // 2x2 samples at (px + 0.25 | 0.75, py + 0.25 | 0.75). Pixel (0, 0): corner A = (0.5, 0.5).
    //   (0.25, *) are left of x = 0.5: out. (0.75, 0.25) is below y = 0.5: out.
    //   (0.75, 0.75): inside (x > 0.5, y > 0.5, x + y = 1.5 < 7): in. Coverage 1/4.
    // Pixel (3, 3) (center x + y = 7 exactly on the hypotenuse): samples x + y = 6.5, 7, 7, 7.5 -> only the
    //   first strictly inside; the two on the edge are not owned: 1/4.
    const ReferenceFrame r = renderReference(oneTriangle(false, {0, 0, 1}), identityFrame(), 2);
    EXPECT_EQ(r.coverage[index(0, 0)], 0.25);
    EXPECT_EQ(r.coverage[index(3, 3)], 0.25);
    EXPECT_EQ(r.face[index(3, 3)], ReferenceFrame::kMixedFaces);
    EXPECT_EQ(r.coverage[index(1, 1)], 1.0);
}

TEST(ReferenceRenderer, InterpolatesThePositionPerspectiveCorrectly) {
    // A perspective camera (fov 90: x_ndc = x / -z, y_ndc = y / -z; near 0.5, far 4) and a triangle slanted
    // in depth, in the plane x + z = -2 (normal (1, 0, 1)/sqrt 2, facing the eye):
    //   A = (-0.5, -0.5, -1.5) -> NDC (-1/3, -1/3);  B = (1, -0.5, -3) -> (1/3, -1/6);  C = (-0.5, 1, -1.5) -> (-1/3, 2/3).
    // Pixel (3, 4): center (3.5, 4.5) -> NDC (3.5/4 - 1, 4.5/4 - 1) = (-0.125, 0.125), inside ABC.
    // Its ray t (-0.125, 0.125, -1) meets the plane where -t = -2 + 0.125 t: t = 2 / 1.125 = 1.777778,
    //   p = (-0.222222, 0.222222, -1.777778), |p| = sqrt(3.259259) = 1.805342.
    // Light at the eye: L = V = -p/|p|; N.(-p) = (0.222222 + 1.777778)/sqrt 2 = sqrt 2, N.L = 1.414214/1.805342
    //   = 0.783349; R.V = 2 (N.L)(N.V) - L.V = 2 * 0.613636 - 1 = 0.227273; n = 1.
    // color = 0.1 + 0.5 * 0.783349 + 0.3 * 0.227273 = 0.1 + 0.391675 + 0.068182 = 0.559857.
    // Screen-linear (affine) interpolation would put p at A + 0.3125 (B - A) + 0.40625 (C - A)
    //   = (-0.03125, 0.109375, -1.96875): N.L = 0.717134, color 0.467137, 0.09 lower.
    const double h = std::sqrt(0.5);
    const Model m = triangles(
        {{glm::dvec3(-0.5, -0.5, -1.5), glm::dvec3(h, 0, h), glm::dvec3(0)}, {glm::dvec3(1, -0.5, -3), glm::dvec3(h, 0, h), glm::dvec3(1, 0, 0)},
         {glm::dvec3(-0.5, 1, -1.5), glm::dvec3(h, 0, h), glm::dvec3(0, 1, 0)}},
        {0, 1, 2});
    FrameSpec f = identityFrame();
    const double n = 0.5, fa = 4.0;
    f.camera.projection = glm::dmat4(0.0);
    f.camera.projection[0][0] = f.camera.projection[1][1] = 1.0;
    f.camera.projection[2][2] = (fa + n) / (n - fa);
    f.camera.projection[2][3] = -1.0;
    f.camera.projection[3][2] = 2.0 * fa * n / (n - fa);
    f.light.position = {0, 0, 0};
    const ReferenceFrame r = renderReference(m, f);
    ASSERT_EQ(r.coverage[index(3, 4)], 1.0);
    EXPECT_NEAR(r.color[index(3, 4)].r, 0.559857, 1e-6);
}

TEST(ModelReference, TheHousesOwnMaterialAndTextureAreThePapersCoefficientsAndBrick) {
    // A frame that names neither draws each material's own; the house's are
    // the request's defaults, so naming them changes no pixel.
    const Model& house = builtinHouse();
    FrameSpec f;
    f.width = f.height = 96;
    View v;
    v.orientation = fromYawPitchRoll({30, 20, 0});
    f.camera = cameraMatrices(v, house.bounds, 1.0);
    f.filter = TextureFilter::Bilinear;
    FrameSpec named = f;
    named.material = Material{};
    named.texture = TextureName::Brick;
    const ReferenceFrame a = renderReference(house, f), b = renderReference(house, named);
    ASSERT_EQ(a.color.size(), b.color.size());
    for (std::size_t i = 0; i < a.color.size(); ++i) ASSERT_EQ(a.color[i], b.color[i]) << i;
    named.texture = TextureName::Wood;  // and the frame's texture is drawn where it names one
    const ReferenceFrame wood = renderReference(house, named);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i) differ += a.color[i] != wood.color[i];
    EXPECT_GT(differ, a.color.size() / 10);
}

TEST(ModelReference, UsesEachMaterialOrTheFramesWhenItOverrides) {
    Model house = builtinHouse();
    house.materials[0].diffuse = {1, 0, 0};  // red, no highlight
    house.materials[0].ambient = {1, 0, 0};
    house.materials[0].specular = glm::dvec3(0.0);
    FrameSpec f;
    f.width = f.height = 32;
    f.camera = cameraMatrices(View{}, house.bounds, 1.0);
    f.texture = TextureName::None;
    const glm::dvec3 own = renderReference(house, f).at(16, 16);
    EXPECT_GT(own.r, 0.5);
    EXPECT_EQ(own.g, 0.0);
    f.material = Material{};  // the frame's white material on every one
    const glm::dvec3 overridden = renderReference(house, f).at(16, 16);
    EXPECT_GT(overridden.g, 0.5);
}

TEST(ModelReference, IsLinearInTrianglesNotQuadratic) {
    // The house's reference numbers coplanar faces pairwise (quadratic, for 14
    // triangles); a model's surfaces are found by shared vertices. The bunny
    // (69,666 triangles) at 64x64 takes about 0.1 s: a quadratic step would take minutes.
    const Model bunny = loadModel("/usr/share/glmark2/models/bunny.obj");
    const ModelView view = modelAccuracyViews(bunny.bounds, 64, 64).front();
    const auto start = std::chrono::steady_clock::now();
    const ReferenceFrame frame = renderReference(bunny, modelAccuracyFrame(bunny, view, 64, 64), 1);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 5.0);  // loose for ASan
    double covered = 0;
    for (double c : frame.coverage) covered += c;
    EXPECT_GT(covered, 64 * 64 / 10);
}

}  // namespace
}  // namespace glserve
