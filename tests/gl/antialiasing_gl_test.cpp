// Issue 12's anti-aliasing methods on llvmpipe: each smooths the silhouette
// against the 8x8-supersampled reference, and each does what it says: the
// shader resolve is the blit's, SSAA 2x2 is the double-size frame box-filtered,
// FXAA leaves flat interiors alone, gpaa changes only the pixels a visible
// edge crosses and reaches MSAA 4's edge error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "model/paper_mesh.h"
#include "model/camera.h"
#include "testing/shape_gen.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

class AntialiasingGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { renderer_ = std::make_unique<Renderer>(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{&builtinHouse()}); }
    static void TearDownTestSuite() { renderer_.reset(); }
    static Image render(FrameSpec f, AntialiasingChoice aa) {
        f.antialiasing = aa.method;
        f.msaaSamples = aa.msaaSamples;
        return renderer_->render(f).image;
    }
    static inline std::unique_ptr<Renderer> renderer_;
};

// A turned view of the house: slanted silhouette edges and roof creases.
FrameSpec turnedHouse(int width, int height) {
    View view;
    view.orientation = fromYawPitchRoll({30, 20, 0});
    FrameSpec f = accuracyFrame(view, width, height);
    f.filter = TextureFilter::Bilinear;
    return f;
}

int maxChannelDifference(const Image& a, const Image& b) {
    int worst = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])));
    return worst;
}

TEST_F(AntialiasingGLTest, EveryMethodCutsTheEdgeErrorAgainstTheSupersampledReference) {
    const FrameSpec f = turnedHouse(128, 128);
    const ReferenceFrame truth = renderReference(builtinHouse(), f, 8);
    const double none = compareWithReference(render(f, {Antialiasing::Msaa, 0}), truth, truth).edge.rmse;
    ASSERT_GT(none, 4.0 / 255) << "the aliased frame should be well off at its edges";
    for (const char* name : {"msaa2", "msaa4", "msaa2-shader", "msaa4-shader", "fxaa", "ssaa2", "gpaa"}) {
        const AntialiasingChoice aa = *parseAntialiasing(name);
        if (aa.method == Antialiasing::MsaaShader && !renderer_->shaderResolve()) continue;
        const Image gl = render(f, aa);
        const FrameError e = compareWithReference(gl, truth, truth);
        SCOPED_TRACE(std::string(name) + ": edge " + describe(e.edge) + "; interior " + describe(e.interior));
        const Image expected = test_support::imageFromColors(truth.width, truth.height, truth.color);
        const test_support::ImageFailureDump dump(name, gl, expected);
        EXPECT_LT(e.edge.rmse, 0.85 * none) << "no better than no anti-aliasing (" << none * 255 << "/255)";
    }
}

TEST_F(AntialiasingGLTest, TheShaderResolveIsTheBlitResolve) {
    if (!renderer_->shaderResolve()) GTEST_SKIP() << "no GLES 3.1 here: " << renderer_->context().glVersion();
    const FrameSpec f = turnedHouse(160, 120);
    for (const int samples : {2, 4}) {
        const Image blit = render(f, {Antialiasing::Msaa, samples});
        const Image shader = render(f, {Antialiasing::MsaaShader, samples});
        const Image single = render(f, {Antialiasing::Msaa, 0});
        const test_support::ImageFailureDump dump("msaa" + std::to_string(samples), shader, blit);
        // The same samples, the same mean: at most a rounding apart.
        EXPECT_LE(maxChannelDifference(blit, shader), 1) << samples << " samples";
        EXPECT_GT(maxChannelDifference(single, shader), 16) << "the shader resolve left the edges aliased";
    }
}

TEST_F(AntialiasingGLTest, Ssaa2IsTheDoubleSizeFrameBoxFiltered) {
    const FrameSpec f = turnedHouse(96, 72);
    const Image ssaa = render(f, {Antialiasing::Ssaa2, 0});
    FrameSpec big = f;
    big.width *= 2;
    big.height *= 2;  // the same aspect, so the same camera
    const Image large = render(big, {Antialiasing::Msaa, 0});
    ASSERT_EQ(ssaa.width, f.width);
    ASSERT_EQ(ssaa.height, f.height);
    Image expected(f.width, f.height, 4);
    expected.bottomUp = false;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x)
            for (int c = 0; c < 4; ++c) {
                int sum = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) sum += large.at(2 * x + dx, 2 * y + dy)[c];
                expected.at(x, y)[c] = static_cast<std::uint8_t>((sum + 2) / 4);
            }
    const test_support::ImageFailureDump dump("ssaa2", ssaa, expected);
    EXPECT_LE(maxChannelDifference(ssaa, expected), 1);
}

// Pixels whose 3x3 neighbourhood shows one face entirely, and of those how
// many differ between two frames; pixels of the silhouette (20-80% covered),
// and how many differ.
struct ChangeCount {
    std::size_t interior = 0, interiorChanged = 0, edge = 0, edgeChanged = 0;
};

ChangeCount changesAgainst(const Image& plain, const Image& other, const ReferenceFrame& coverage) {
    ChangeCount n;
    for (int y = 1; y + 1 < plain.height; ++y)
        for (int x = 1; x + 1 < plain.width; ++x) {
            bool inside = true;
            const int face = coverage.face[std::size_t(y) * plain.width + x];
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    inside = inside && coverage.face[std::size_t(y + dy) * plain.width + x + dx] == face &&
                             face != ReferenceFrame::kMixedFaces;
            const double c = coverage.coverage[std::size_t(y) * plain.width + x];
            const bool changed = std::memcmp(plain.at(x, y), other.at(x, y), 3) != 0;
            if (inside) {
                ++n.interior;
                n.interiorChanged += changed;
            } else if (c > 0.2 && c < 0.8) {
                ++n.edge;
                n.edgeChanged += changed;
            }
        }
    return n;
}

TEST_F(AntialiasingGLTest, FxaaLeavesFlatInteriorsAloneAndSoftensTheSilhouette) {
    FrameSpec f = turnedHouse(128, 128);
    f.texture = TextureName::None;  // smooth shading only: no contrast inside a face
    const Image plain = render(f, {Antialiasing::Msaa, 0});
    const Image fxaa = render(f, {Antialiasing::Fxaa, 0});
    const ChangeCount n = changesAgainst(plain, fxaa, renderReference(builtinHouse(), f, 4));
    const test_support::ImageFailureDump dump("fxaa", fxaa, plain);
    ASSERT_GT(n.interior, 1000u);
    ASSERT_GT(n.edge, 50u);
    EXPECT_EQ(n.interiorChanged, 0u) << "of " << n.interior << " interior pixels";
    EXPECT_GT(double(n.edgeChanged) / n.edge, 0.5) << n.edgeChanged << " of " << n.edge << " silhouette pixels changed";
}

TEST_F(AntialiasingGLTest, GpaaEdgeErrorIsAtMostMsaa4sOverTheBenchViews) {
    const auto views = accuracyViews();
    std::vector<double> gpaa, msaa4;
    for (std::size_t i = 0; i < views.size(); i += std::max<std::size_t>(1, views.size() / 8)) {
        FrameSpec f = accuracyFrame(views[i].second, 160, 160);
        f.filter = TextureFilter::Bilinear;
        const ReferenceFrame truth = renderReference(builtinHouse(), f, 8);
        const double none = compareWithReference(render(f, {Antialiasing::Msaa, 0}), truth, truth).edge.rmse;
        const Image edges = render(f, {Antialiasing::Gpaa, 0});
        gpaa.push_back(compareWithReference(edges, truth, truth).edge.rmse);
        msaa4.push_back(compareWithReference(render(f, {Antialiasing::Msaa, 4}), truth, truth).edge.rmse);
        const test_support::ImageFailureDump dump(views[i].first, edges,
                                                  test_support::imageFromColors(truth.width, truth.height, truth.color));
        EXPECT_LE(gpaa.back(), none) << views[i].first << ": gpaa " << gpaa.back() * 255 << "/255, none " << none * 255;
        std::printf("  %-16s edge RMSE: none %5.2f  gpaa %5.2f  msaa4 %5.2f (/255)\n", views[i].first.c_str(), none * 255,
                    gpaa.back() * 255, msaa4.back() * 255);
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    };
    EXPECT_LE(median(gpaa), median(msaa4)) << "median edge RMSE: gpaa " << median(gpaa) * 255 << "/255, msaa4 "
                                           << median(msaa4) * 255 << "/255";
}

// The pass touches only the pixels its lines cover, and the depth test keeps
// the edges that faces hide off the frame: inside a face (the pixel and its
// 8 neighbours one face entirely) the textured frame is the plain one, byte
// for byte; along the silhouette most pixels change.
TEST_F(AntialiasingGLTest, GpaaChangesOnlyPixelsThatVisibleEdgesCross) {
    const FrameSpec f = turnedHouse(160, 160);
    const Image plain = render(f, {Antialiasing::Msaa, 0});
    const Image edges = render(f, {Antialiasing::Gpaa, 0});
    const ChangeCount n = changesAgainst(plain, edges, renderReference(builtinHouse(), f, 4));
    const test_support::ImageFailureDump dump("gpaa", edges, plain);
    ASSERT_GT(n.interior, 2000u);
    ASSERT_GT(n.edge, 50u);
    EXPECT_EQ(n.interiorChanged, 0u) << "of " << n.interior << " interior pixels";
    EXPECT_GT(double(n.edgeChanged) / n.edge, 0.7) << n.edgeChanged << " of " << n.edge << " silhouette pixels changed";
}

// A hard case: the eye inside the house (it has no floor), so that edges run
// behind the eye and GL clips their lines at the near plane, and the walls
// around fill the frame. Still only the pixels the edges cross change: the
// lines land where the faces meet, clipped or not. (A room seen from inside
// hides none of its edges: the depth check is the test above's.)
TEST_F(AntialiasingGLTest, GpaaHoldsWithTheEyeInsideAndEdgesBehindIt) {
    View view;
    view.orientation = fromYawPitchRoll({20, -15, 0});
    view.distance = 0.3;
    FrameSpec f = accuracyFrame(view, 160, 160);
    f.filter = TextureFilter::Bilinear;
    const Image plain = render(f, {Antialiasing::Msaa, 0});
    const Image edges = render(f, {Antialiasing::Gpaa, 0});
    const ChangeCount n = changesAgainst(plain, edges, renderReference(builtinHouse(), f, 4));
    const test_support::ImageFailureDump dump("gpaa-inside", edges, plain);
    ASSERT_GT(n.interior, 5000u);
    EXPECT_EQ(n.interiorChanged, 0u) << "of " << n.interior << " interior pixels";
    EXPECT_NE(std::memcmp(plain.pixels.data(), edges.pixels.data(), plain.pixels.size()), 0) << "no edge was drawn";
}

// A smooth closed model (welded, no seams): only its silhouette is drawn as
// edges, chosen per view; the pixels well inside it are the plain frame's,
// and its silhouette comes closer to the supersampled reference.
TEST_F(AntialiasingGLTest, GpaaOnASmoothModelDrawsItsSilhouetteAlone) {
    const Model sphere = sphereModel(3);
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&sphere});
    const std::vector<ModelView> views = modelAccuracyViews(sphere.bounds, 128, 128);
    FrameSpec f = modelAccuracyFrame(sphere, views.front(), 128, 128);
    f.filter = TextureFilter::Bilinear;
    auto draw = [&](Antialiasing method) {
        f.antialiasing = method;
        f.msaaSamples = 0;
        return renderer.render(f).image;
    };
    const Image plain = draw(Antialiasing::Msaa), edges = draw(Antialiasing::Gpaa);
    const ReferenceFrame truth = renderReference(sphere, f, 8);
    std::size_t inside = 0, insideChanged = 0;
    for (int y = 1; y + 1 < f.height; ++y)
        for (int x = 1; x + 1 < f.width; ++x) {
            bool covered = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) covered = covered && truth.coverage[std::size_t(y + dy) * f.width + x + dx] == 1.0;
            if (!covered) continue;
            ++inside;
            insideChanged += std::memcmp(plain.at(x, y), edges.at(x, y), 3) != 0;
        }
    const test_support::ImageFailureDump dump("sphere-gpaa", edges, plain);
    ASSERT_GT(inside, 1000u);
    EXPECT_EQ(insideChanged, 0u) << "of " << inside << " pixels inside the sphere";
    const double none = compareWithReference(plain, truth, truth).edge.rmse;
    const double gpaa = compareWithReference(edges, truth, truth).edge.rmse;
    f.msaaSamples = 4;
    f.antialiasing = Antialiasing::Msaa;
    const double msaa4 = compareWithReference(renderer.render(f).image, truth, truth).edge.rmse;
    std::printf("  sphere silhouette RMSE: none %.2f, gpaa %.2f, msaa4 %.2f (/255)\n", none * 255, gpaa * 255, msaa4 * 255);
    EXPECT_LE(gpaa, msaa4) << "silhouette RMSE: gpaa " << gpaa * 255 << "/255, msaa4 " << msaa4 * 255 << "/255";
}

// gpaa leaves no GL state behind that changes the next frame (the depth
// test, the framebuffers, texture units), and takes any size. Every
// renderer's warm-up draws a gpaa frame, so ReferenceGLTest's accuracy
// already holds only if it leaves none; this checks it frame by frame.
TEST_F(AntialiasingGLTest, AFrameAfterAGpaaFrameIsTheSameAsBefore) {
    const FrameSpec f = turnedHouse(96, 80);
    for (const char* name : {"none", "msaa4", "fxaa", "ssaa2", "gpaa"}) {
        const AntialiasingChoice aa = *parseAntialiasing(name);
        const Image before = render(f, aa);
        render(f, {Antialiasing::Gpaa, 0});
        EXPECT_TRUE(render(f, aa) == before) << name << " after gpaa";
    }
    for (const auto& [width, height] : {std::pair{1, 1}, std::pair{1, 7}, std::pair{9, 1}}) {
        const Image tiny = render(turnedHouse(width, height), {Antialiasing::Gpaa, 0});
        EXPECT_EQ(tiny.width, width);
        EXPECT_EQ(tiny.height, height);
    }
}

// auto, the request's default: gpaa for the house; for a model, per frame, gpaa where it has
// few seams and triangles a pixel (a smooth sphere), MSAA 4 where it has many (the same sphere
// split into facets: every edge a seam), byte for byte, and the frame says which.
TEST_F(AntialiasingGLTest, AutoIsGpaaForTheHouseAndChosenPerFrameForAModel) {
    const FrameSpec house = turnedHouse(96, 80);
    const RenderedFrame autoHouse = renderer_->render([&] { FrameSpec f = house; f.antialiasing = Antialiasing::Auto; return f; }());
    EXPECT_TRUE(autoHouse.image == render(house, {Antialiasing::Gpaa, 0}));
    EXPECT_EQ(antialiasingName(autoHouse.antialiasing), "gpaa");
    // A vertex per corner with its face's normal: flat shading, a seam at every edge.
    const auto faceted = [](int subdivisions) {
        Model m = sphereModel(subdivisions);
        Primitive& p = m.primitives[0];
        Primitive flat;
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            const glm::vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]], c = p.positions[p.indices[t + 2]];
            const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
            for (const glm::vec3& v : {a, b, c}) {
                flat.indices.push_back(static_cast<std::uint32_t>(flat.positions.size()));
                flat.positions.push_back(v);
                flat.normals.push_back(n);
            }
        }
        p = std::move(flat);
        return m;
    };
    // Smooth: gpaa. Faceted, 1,280 triangles on a 96x96 frame (0.21 a pixel of
    // its disc): SSAA 2x2. Faceted, 80 triangles (0.013 a pixel): MSAA 4.
    const Model smooth = sphereModel(3), dense = faceted(3), coarse = faceted(1);
    for (const auto& [model, expected] : {std::pair<const Model*, const char*>{&smooth, "gpaa"}, {&dense, "ssaa2"}, {&coarse, "msaa4"}}) {
        Renderer renderer(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{model});
        FrameSpec f = modelAccuracyFrame(*model, modelAccuracyViews(model->bounds, 96, 96).front(), 96, 96);
        f.antialiasing = Antialiasing::Auto;
        const RenderedFrame chosen = renderer.render(f);
        EXPECT_EQ(antialiasingName(chosen.antialiasing), expected);
        const DrawEstimate e = renderer.estimate(f);
        std::printf("%s: %.3f triangles, %.3f seams a pixel\n", expected, double(e.triangles) / e.pixels, double(e.seams) / e.pixels);
        const AntialiasingChoice same = chosen.antialiasing.method == Antialiasing::Msaa ? AntialiasingChoice{Antialiasing::Msaa, 4}
                                                                                          : AntialiasingChoice{chosen.antialiasing.method, 0};
        f.antialiasing = same.method;
        f.msaaSamples = same.msaaSamples;
        EXPECT_TRUE(chosen.image == renderer.render(f).image) << expected;
    }
    // Twice a frame past the GL's largest side is not drawn by SSAA: MSAA 4 instead.
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{&dense});
    const int side = renderer.maxSide() / 2 + 1;
    FrameSpec wide = modelAccuracyFrame(dense, modelAccuracyViews(dense.bounds, side, 8).front(), side, 8);
    wide.antialiasing = Antialiasing::Auto;
    EXPECT_EQ(antialiasingName(renderer.resolvedAntialiasing(wide)), "msaa4");
}

// Past its line budget a gpaa frame is the plain frame, and says so.
TEST_F(AntialiasingGLTest, AGpaaFramePastItsLineBudgetIsLeftAliasedAndSaysSo) {
    const Model sphere = sphereModel(3);
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&sphere});
    FrameSpec f = modelAccuracyFrame(sphere, modelAccuracyViews(sphere.bounds, 96, 96).front(), 96, 96);
    f.antialiasing = Antialiasing::Gpaa;
    const RenderedFrame within = renderer.render(f);
    ASSERT_GT(within.draw.edgeLines, 10u);
    EXPECT_FALSE(within.draw.edgeLinesOverflowed);
    renderer.setMaxEdgeLines(10);
    const RenderedFrame past = renderer.render(f);
    EXPECT_TRUE(past.draw.edgeLinesOverflowed);
    EXPECT_EQ(past.draw.edgeLines, 0u);
    f.antialiasing = Antialiasing::Msaa;
    EXPECT_TRUE(past.image == renderer.render(f).image) << "the frame past the budget is not the plain one";
    EXPECT_FALSE(within.image == past.image);
}

TEST_F(AntialiasingGLTest, SwitchingBetweenTwoMethodsAllocatesNothingOnceWarm) {
    const FrameSpec f = turnedHouse(200, 150);
    render(f, {Antialiasing::Fxaa, 0});
    render(f, {Antialiasing::Ssaa2, 0});
    const long warm = renderer_->targetAllocations();
    for (int i = 0; i < 4; ++i) render(f, i % 2 ? AntialiasingChoice{Antialiasing::Fxaa, 0} : AntialiasingChoice{Antialiasing::Ssaa2, 0});
    EXPECT_EQ(renderer_->targetAllocations(), warm);
}

TEST_F(AntialiasingGLTest, MethodsWithoutSamplesRefuseThem) {
    FrameSpec f = turnedHouse(64, 64);
    f.antialiasing = Antialiasing::Fxaa;
    f.msaaSamples = 4;
    try {
        renderer_->render(f);
        ADD_FAILURE() << "fxaa with 4 samples was rendered";
    } catch (const RenderError& e) {
        EXPECT_EQ(e.field, "aa") << e.what();
    }
}

}  // namespace
}  // namespace glserve
