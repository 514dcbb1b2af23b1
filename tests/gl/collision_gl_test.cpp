// The hard case of issue 11, item 4: the eye a thousandth of a unit from a face, with a second face
// 1e-5 behind it. The near plane follows the surface, so the front face is neither cut nor lost to the
// one behind (no z-fighting): the GL frame matches the double-precision reference.
#include <gtest/gtest.h>

#include <memory>

#include "model/paper_mesh.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

Primitive quad(double z, double half, std::uint32_t material) {
    Primitive p;
    const auto h = static_cast<float>(half), fz = static_cast<float>(z);
    p.positions = {{-h, -h, fz}, {h, -h, fz}, {h, h, fz}, {-h, h, fz}};
    p.normals.assign(4, {0.0f, 0.0f, 1.0f});
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = material;
    return p;
}

PhongMaterial matte(glm::dvec3 diffuse) {
    PhongMaterial m;
    m.ambient = diffuse * 0.3;
    m.diffuse = diffuse;
    return m;
}

// The white face at z = 0 and a larger blue one 1e-5 behind it, whose
// bounding sphere reaches nearer the eye so that the renderer's nearest-first
// order draws it first (a depth test that cannot tell them apart then keeps
// the blue); a small
// quad at z = -2 moves the model's centre a unit behind the faces, so that a
// near plane fitted to the centre's distance would cut the white face.
Model faceBeforeFace() {
    Model m;
    m.name = "face before face";
    m.materials = {matte({0.9, 0.9, 0.9}), matte({0.1, 0.1, 0.9})};
    m.primitives = {quad(-1e-5, 1.2, 1), quad(0.0, 1.0, 0), quad(-2.0, 0.1, 0)};
    m.bounds = {{-1.2, -1.2, -2}, {1.2, 1.2, 0}};
    m.surface = SurfaceBvh::build(m);
    return m;
}

class CollisionGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        model_ = std::make_unique<Model>(faceBeforeFace());
        renderer_ = std::make_unique<Renderer>(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{model_.get()});
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        model_.reset();
    }

    // The eye 1e-3 in front of the white face, looking at it.
    static FrameSpec closeUp(std::optional<double> surfaceDistance) {
        View v;
        v.distance = 1.001;  // the centre is at z = -1
        FrameSpec f;
        f.width = f.height = 128;
        f.camera = cameraMatrices(v, model_->bounds, 1.0, surfaceDistance);
        f.model = 0;
        f.lod.level = 0;
        f.light.position = {0.0, 0.0, 1.0};  // eye space: a light just behind the eye
        return f;
    }

    static inline std::unique_ptr<Model> model_;
    static inline std::unique_ptr<Renderer> renderer_;
};

TEST_F(CollisionGLTest, WithTheEyeAThousandthFromAFaceTheFrameMatchesTheReference) {
    View v;
    v.distance = 1.001;
    const double surface = model_->surface.distance(eyePosition(v, model_->bounds));
    ASSERT_NEAR(surface, 1e-3, 1e-12);
    const FrameSpec f = closeUp(surface);
    EXPECT_LT(f.camera.nearPlane, 1e-3);
    const Image gl = renderer_->render(f).image;
    const ReferenceFrame reference = renderReference(*model_, f, 1);
    const FrameError e = compareWithReference(gl, reference, reference);
    SCOPED_TRACE("interior " + describe(e.interior));
    EXPECT_GE(e.interior.pixels, 120u * 120u);  // the white face fills the frame
    EXPECT_LE(e.interior.maxAbs, 2.0 / 255 + 1e-9);
    // The face is white, not the blue one behind it (which a cut or a tie would show).
    const std::uint8_t* centre = gl.at(64, 64);
    EXPECT_GT(centre[0], 150);
    EXPECT_GT(reference.at(64, 64).r, 0.6);
}

// The same frame with a near plane of 1e-10 (cameraMatrices never goes below
// 1e-7 of the radius): 24-bit depth then steps by more than the 1e-5 between
// the faces, the blue one drawn first wins, and the frame no longer matches.
// This is what the test above guards.
TEST_F(CollisionGLTest, ANearPlaneFarTooCloseLosesTheFaceToTheOneBehind) {
    FrameSpec f = closeUp(1e-3);
    const double n = 1e-10, far = f.camera.farPlane;
    f.camera.nearPlane = n;
    f.camera.projection[2][2] = (far + n) / (n - far);
    f.camera.projection[3][2] = 2.0 * far * n / (n - far);
    const Image gl = renderer_->render(f).image;
    const ReferenceFrame reference = renderReference(*model_, f, 1);
    const FrameError e = compareWithReference(gl, reference, reference);
    EXPECT_GT(e.interior.over2, 0.5) << describe(e.interior);
}

// Without the surface's distance the near plane is fitted to the centre
// (a unit away): it lies beyond the white face and cuts it.
TEST_F(CollisionGLTest, ANearPlaneFittedToTheCentreCutsTheFace) {
    const FrameSpec f = closeUp(std::nullopt);
    EXPECT_GT(f.camera.nearPlane, 1e-3);
    const Image gl = renderer_->render(f).image;
    EXPECT_LT(gl.at(64, 64)[0], 100);  // the blue face shows through
}


// The near plane's cosine: a small triangle facing the eye 1e-2 from it,
// near the frustum's corner, is 0.88 of that distance deep. The near plane
// from the surface distance (0.99 x cos(corner) x 1e-2, cos = 0.86 at 45
// degrees) keeps it; one at 0.99 x 1e-2, without the cosine, cuts it away.
TEST(CollisionCornerGLTest, AFaceNearTheFrustumsCornerIsNotCutByTheNearPlane) {
    const double s = 1e-2, t = std::tan(M_PI / 8);
    const glm::dvec3 u = glm::normalize(glm::dvec3(0.9 * t, 0.9 * t, -1.0));
    const glm::dvec3 e1 = glm::normalize(glm::cross(u, glm::dvec3(0, 1, 0))), e2 = glm::cross(u, e1);
    Model m;
    m.name = "corner";
    m.materials = {matte({0.9, 0.9, 0.9}), matte({0.1, 0.1, 0.9})};
    Primitive tri;
    for (const glm::dvec3& q : {s * u + 0.1 * s * e1, s * u - 0.05 * s * e1 + 0.087 * s * e2, s * u - 0.05 * s * e1 - 0.087 * s * e2})
        tri.positions.push_back(glm::vec3(q));
    tri.normals.assign(3, glm::vec3(-u));
    tri.indices = {0, 2, 1};  // counter-clockwise as the eye sees it: a front face
    m.primitives = {tri, quad(-2.0, 1.0, 1)};  // white before a blue wall
    m.bounds = {{-1, -1, -2}, {1, 1, 0}};
    for (const glm::vec3& q : tri.positions) {
        m.bounds.min = glm::min(m.bounds.min, glm::dvec3(q));
        m.bounds.max = glm::max(m.bounds.max, glm::dvec3(q));
    }
    m.surface = SurfaceBvh::build(m);
    // The eye at the model-space origin, looking down -Z.
    const glm::dvec3 c = m.bounds.center();
    View v;
    v.offset = {c.x, c.y};
    v.distance = -c.z;
    ASSERT_NEAR(glm::length(eyePosition(v, m.bounds)), 0.0, 1e-12);
    const double surface = m.surface.distance(eyePosition(v, m.bounds));
    ASSERT_GT(surface, 0.99 * s);
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&m});
    FrameSpec f;
    f.width = f.height = 128;
    f.model = 0;
    f.lod.level = 0;
    f.light.position = {0.0, 0.0, 0.0};
    f.camera = cameraMatrices(v, m.bounds, 1.0, surface);
    const Image kept = renderer.render(f).image;
    EXPECT_GT(kept.at(121, 6)[0], 150) << "the white corner triangle is missing: the near plane cut it";
    const ReferenceFrame reference = renderReference(m, f, 1);
    EXPECT_NEAR(reference.at(121, 6).r, kept.at(121, 6)[0] / 255.0, 2.0 / 255);
    // Without the cosine: a near plane at 0.99 of the distance.
    const double n = 0.99 * surface, far = f.camera.farPlane;
    f.camera.nearPlane = n;
    f.camera.projection[2][2] = (far + n) / (n - far);
    f.camera.projection[3][2] = 2.0 * far * n / (n - far);
    EXPECT_LT(renderer.render(f).image.at(121, 6)[0], 100) << "a near plane without the cosine should cut it: the blue wall shows";
}

}  // namespace
}  // namespace glserve
