// Numerical hard cases: each frame is rendered to a float target whose color
// before the shader's clamp must be finite everywhere, then rendered to 8 bits
// and must match the CPU reference.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "model/paper_mesh.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "testing/shader_variants.h"

namespace glserve {
namespace {

// Tolerances, stated once: interior pixels within 2/255 of the reference
// (where the frame has an interior) and at most 2% of the model's edge pixels
// off by more than 2/255 (edges fall where the rasterizer's snapping puts them).
constexpr double kInteriorMax = 2.0 / 255 + 1e-9;
constexpr double kEdgeOver2Share = 0.02;

class HardCasesGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        display_ = EglDisplay::open(EglPlatform::Auto);
        house_ = std::make_unique<Renderer>(display_, std::vector<const Model*>{&builtinHouse()}, tap());
    }
    static void TearDownTestSuite() {
        house_.reset();
        display_.reset();
    }

    // The shaders with the colour before the clamp tapped (testing/shader_variants.h), for float frames.
    static const ShaderSources& tap() {
        static const ShaderSources sources = withUnclampedTap(ShaderSources::builtin());
        return sources;
    }

    static FrameSpec frameFor(const Model& mesh, View view, int width = 128, int height = 128) {
        view = clampView(view, mesh.bounds, width, height);
        FrameSpec f;
        f.width = width;
        f.height = height;
        f.camera = cameraMatrices(view, mesh.bounds, double(width) / height);
        f.msaaSamples = 0;
        // Bilinear: trilinear's level of detail is llvmpipe's approximation,
        // measured in bench/results/speed_vs_error.md, not a numerical hazard.
        f.filter = TextureFilter::Bilinear;
        return f;
    }

    // The assertion every hard case makes.
    static void expectFiniteAndMatching(Renderer& renderer, const Model& mesh, FrameSpec f, bool modelVisible = true) {
        f.floatColor = true;
        const RenderedFrame floats = renderer.render(f);
        // Before the clamp, values above 1 are a highlight, legitimately; NaN,
        // Inf or a negative color is a defect that clamp() would have hidden.
        EXPECT_EQ(nonFinite(floats.unclampedPixels), 0u) << "non-finite channels in the float frame before the clamp";
        std::size_t negative = 0, outOfRange = 0;
        for (float v : floats.unclampedPixels) negative += v < 0.0f;
        for (float v : floats.floatPixels) outOfRange += !(v >= 0.0f && v <= 1.0f);
        EXPECT_EQ(negative, 0u) << "negative channels in the float frame before the clamp";
        EXPECT_EQ(outOfRange, 0u) << "channels outside [0, 1] after the shader's clamp";

        f.floatColor = false;
        const Image image = renderer.render(f).image;
        const ReferenceFrame reference = renderReference(mesh, f, 1);
        const FrameError e = compareWithReference(image, reference, reference);
        if (e.interior.pixels > 0) {
            EXPECT_LE(e.interior.maxAbs, kInteriorMax) << "interior " << describe(e.interior);
        }
        EXPECT_LE(e.edge.over2, kEdgeOver2Share) << "edge " << describe(e.edge);
        if (modelVisible) {
            EXPECT_GT(e.interior.pixels + e.edge.pixels, 0u) << "the model is not in the frame at all";
        }
    }

    static std::size_t nonFinite(const std::vector<float>& values) {
        std::size_t n = 0;
        for (float v : values) n += !std::isfinite(v);
        return n;
    }

    static FrameSpec untextured(FrameSpec f) {
        f.texture = TextureName::None;
        f.material = Material{};
        f.material->diffuse = glm::dvec3(0.5);
        return f;
    }

    static View turned(double yaw, double pitch, double roll = 0.0) {
        View v;
        v.orientation = fromYawPitchRoll({yaw, pitch, roll});
        return v;
    }

    static inline std::shared_ptr<EglDisplay> display_;
    static inline std::unique_ptr<Renderer> house_;
};

// The house with its normals edited past the loader (which would repair or normalize them).
Model withNormals(const std::function<void(std::vector<glm::vec3>&)>& edit) {
    Model mesh = builtinHouse();
    edit(mesh.primitives.at(0).normals);
    return mesh;
}

TEST_F(HardCasesGLTest, ZeroNormalsThatBypassTheLoader) {
    // The loader repairs zero normals; the shader must survive them anyway.
    const Model mesh = withNormals([](auto& v) { v[0] = v[2] = v[12] = glm::vec3(0.0f); });
    Renderer renderer(display_, {&mesh}, tap());
    expectFiniteAndMatching(renderer, mesh, untextured(frameFor(mesh, turned(20, 10))));
}

// One triangle in the plane z = 0, counter-clockwise seen from +z, whose
// vertex normals are all zero: every fragment takes the face-normal fallback.
Model zeroNormalTriangle() {
    Model mesh = builtinHouse();  // its material: the paper's, double-sided
    Primitive& p = mesh.primitives.at(0);
    p.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    p.normals.assign(3, glm::vec3(0.0f));
    p.texCoords = {{0, 0}, {1, 0}, {0.5, 1}};
    p.indices = {0, 1, 2};
    p.edges.reset();  // the upload builds the triangle's own
    mesh.bounds = {{-1, -1, 0}, {1, 1, 0}};
    return mesh;
}

TEST_F(HardCasesGLTest, TheFallbackNormalFacesTheViewerFromEitherSide) {
    // The fallback face normal is turned towards the eye; a back-facing
    // fragment must not turn it away again (only ambient would remain).
    const Model mesh = zeroNormalTriangle();
    Renderer renderer(display_, {&mesh}, tap());
    for (double yaw : {0.0, 180.0}) {
        SCOPED_TRACE(yaw == 0.0 ? "from the front" : "from the back");
        FrameSpec f = untextured(frameFor(mesh, turned(yaw, 0)));
        f.material->specular = glm::dvec3(0.0);  // ambient + diffuse only: 0.2 + 0.4 N.L
        expectFiniteAndMatching(renderer, mesh, f);
        const Image image = renderer.render(f).image;
        // At the center the light (eye space 0, 0, 2) is nearly head-on: N.L > 0.99.
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(64, 64)[c], (0.2 + 0.4 * 0.995) * 255, 2) << "channel " << c;
    }
}

TEST_F(HardCasesGLTest, ZeroNormalsAreLitByTheirFaceUnderAnObliqueLight) {
    // Seen at an angle, with the light off to one side, the face's normal and
    // any fixed fallback (the eye's +Z) give different N.L everywhere.
    const Model mesh = zeroNormalTriangle();
    Renderer renderer(display_, {&mesh}, tap());
    for (double yaw : {50.0, -50.0, 130.0}) {
        SCOPED_TRACE("yaw " + std::to_string(yaw));
        FrameSpec f = untextured(frameFor(mesh, turned(yaw, 0)));
        f.light.position = glm::dvec3(6.0, 1.0, -3.0);
        expectFiniteAndMatching(renderer, mesh, f);
    }
}

TEST_F(HardCasesGLTest, WithThePowGuardOffTheFloatFrameShowsTheNaN) {
    // The finiteness check can fire: the same shaders with specularWeight's
    // guards cut out (testing/shader_variants.h) compute pow(R.V, 0.5), undefined
    // in GLSL for R.V < 0 (NaN on llvmpipe), where N.L > 0: the left half of
    // the front face under a light grazing it from the right.
    const Model& mesh = builtinHouse();
    Renderer unguarded(display_, {&mesh}, withoutPowGuard(tap()));
    FrameSpec f = untextured(frameFor(mesh, View{}));
    f.light.position = glm::dvec3(10.0, 0.0, -5.5);
    f.material->shininess = 0.5;
    f.floatColor = true;
    EXPECT_EQ(nonFinite(house_->render(f).unclampedPixels), 0u);
    EXPECT_GT(nonFinite(unguarded.render(f).unclampedPixels), 100u) << "the NaN did not reach the float frame";
}

TEST_F(HardCasesGLTest, NonUnitNormals) {
    const Model mesh = withNormals([](auto& v) {
        for (std::size_t i = 0; i < v.size(); ++i) v[i] *= (i % 2 ? 1e-3f : 40.0f);
    });
    Renderer renderer(display_, {&mesh}, tap());
    expectFiniteAndMatching(renderer, mesh, untextured(frameFor(mesh, turned(20, 10))));
}

TEST_F(HardCasesGLTest, FlippedNormals) {
    // Opposite normals on one face interpolate through zero inside it.
    const Model mesh = withNormals([](auto& v) { v[2] = -v[2]; v[3] = -v[3]; });
    Renderer renderer(display_, {&mesh}, tap());
    expectFiniteAndMatching(renderer, mesh, untextured(frameFor(mesh, View{})));
}

TEST_F(HardCasesGLTest, DegenerateTriangles) {
    // The loader rejects zero-area triangles (mesh_test); drawn anyway, they cover nothing.
    Model mesh = builtinHouse();
    std::vector<std::uint32_t>& indices = mesh.primitives.at(0).indices;
    indices.insert(indices.end(), {0, 0, 1, 3, 3, 3, 0, 1, 0});
    Renderer renderer(display_, {&mesh}, tap());
    expectFiniteAndMatching(renderer, mesh, frameFor(mesh, turned(30, 20)));
}

TEST_F(HardCasesGLTest, CoordinatesNear1e20) {
    Model mesh = builtinHouse();
    for (glm::vec3& position : mesh.primitives.at(0).positions) position *= 1e20f;
    mesh.bounds.min *= 1e20;
    mesh.bounds.max *= 1e20;
    Renderer renderer(display_, {&mesh}, tap());
    View view = turned(30, 20);
    view.distance = 8e20;
    FrameSpec f = frameFor(mesh, view);
    f.light.position = glm::dvec3(1e20, 2e20, 1e20);
    expectFiniteAndMatching(renderer, mesh, f);
}

TEST_F(HardCasesGLTest, ShininessZeroHalfAndTenThousand) {
    for (double n : {0.0, 0.5, 10000.0}) {
        SCOPED_TRACE("shininess " + std::to_string(n));
        FrameSpec f = untextured(frameFor(builtinHouse(), turned(25, 15)));
        f.material->shininess = n;
        expectFiniteAndMatching(*house_, builtinHouse(), f);
    }
}

TEST_F(HardCasesGLTest, LightOnTheSurfaceAndAtAVertex) {
    // Identity view: the front face lies in the eye-space plane z = -6.
    const glm::dvec3 onFace(0.0, 0.0, -6.0), atVertex(-1.0, -1.5, -6.0);
    for (const glm::dvec3& light : {onFace, atVertex}) {
        FrameSpec f = untextured(frameFor(builtinHouse(), View{}));
        f.light.position = light;
        expectFiniteAndMatching(*house_, builtinHouse(), f);
    }
}

TEST_F(HardCasesGLTest, LightAt1e30) {
    for (const glm::dvec3& light : {glm::dvec3(0, 0, 1e30), glm::dvec3(1e30, 1e30, -1e30)}) {
        FrameSpec f = frameFor(builtinHouse(), turned(30, 20));
        f.light.position = light;
        expectFiniteAndMatching(*house_, builtinHouse(), f);
    }
}

TEST_F(HardCasesGLTest, LightBehindAFaceLeaksNoHighlight) {
    // Inside the house, behind the front face: N.L < 0 there while R.V > 0.
    FrameSpec f = untextured(frameFor(builtinHouse(), View{}, 128, 128));
    f.light.position = glm::dvec3(0.0, 0.0, -7.0);
    expectFiniteAndMatching(*house_, builtinHouse(), f);
    const Image image = house_->render(f).image;
    // Only ambient reaches the front face: 0.2 * 255 = 51.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(64, 64)[c], 51, 1);
}

TEST_F(HardCasesGLTest, LightBehindAFaceLeaksNoHighlightAtShininessZero) {
    // Shininess 0 makes the specular weight 1 wherever it applies: a specular
    // term outside the N.L > 0 branch would turn the unlit face white.
    FrameSpec f = untextured(frameFor(builtinHouse(), View{}, 128, 128));
    f.light.position = glm::dvec3(0.0, 0.0, -7.0);
    f.material->shininess = 0.0;
    expectFiniteAndMatching(*house_, builtinHouse(), f);
    const Image image = house_->render(f).image;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(64, 64)[c], 51, 1);
}

TEST_F(HardCasesGLTest, NDotLWithin1e7OfZero) {
    // The light in the front face's plane, 1e-7 in front of it.
    FrameSpec f = untextured(frameFor(builtinHouse(), View{}));
    f.light.position = glm::dvec3(3.0, 0.0, -6.0 + 1e-7);
    expectFiniteAndMatching(*house_, builtinHouse(), f);
}

TEST_F(HardCasesGLTest, StraightDownTheRoofRidge) {
    // The ridge (y = 2) at eye height: both roof slopes pass through the eye, edge-on.
    View v;
    v.offset = {0.0, -1.5};
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), v));
}

TEST_F(HardCasesGLTest, PitchOfNinetyDegreesAndPastIt) {
    for (double pitch : {90.0, -90.0, 120.0, 270.0}) {
        SCOPED_TRACE("pitch " + std::to_string(pitch));
        expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), turned(15, pitch)));
    }
}

TEST_F(HardCasesGLTest, AMillionAccumulatedDrags) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> d(-3.0, 3.0);
    View v;
    for (int i = 0; i < 1'000'000; ++i) v = applyDrag(v, d(rng), d(rng));
    ASSERT_NEAR(norm(v.orientation), 1.0, 1e-12);
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), v));
}

TEST_F(HardCasesGLTest, ADragOf1e12Pixels) {
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), applyDrag(View{}, 1e12, -1e12)));
}

TEST_F(HardCasesGLTest, DistanceAtBothClamps) {
    const DistanceRange range = distanceRange(builtinHouse().bounds);
    View near = turned(0, 90);  // from above: the eye next to the roof
    near.distance = 0.0;        // clamped up to range.min
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), near));
    View far = turned(30, 20);
    far.distance = 1e9;  // clamped down to range.max; a large frame so the faces still show
    EXPECT_DOUBLE_EQ(clampView(near, builtinHouse().bounds, 128, 128).distance, range.min);
    EXPECT_DOUBLE_EQ(clampView(far, builtinHouse().bounds, 1024, 1024).distance, range.max);
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), far, 1024, 1024));
}

TEST_F(HardCasesGLTest, OneByFourThousandAndNinetySixFrames) {
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), turned(20, 10), 1, 4096));
    // With a vertical field of view over one row, the horizontal one spans
    // almost 180 degrees and the house is thinner than a pixel: it may show
    // nowhere, but must agree with the reference and stay finite.
    expectFiniteAndMatching(*house_, builtinHouse(), frameFor(builtinHouse(), turned(20, 10), 4096, 1), false);
}

}  // namespace
}  // namespace glserve
