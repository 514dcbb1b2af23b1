// Frames rendered on the real GL (llvmpipe in CI), asserted on pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "model/paper_mesh.h"
#include "model/camera.h"
#include "codec/png_codec.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

class RenderGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        display_ = EglDisplay::open(EglPlatform::Auto);
        renderer_ = std::make_unique<Renderer>(display_, std::vector<const Model*>{&builtinHouse()});
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        display_.reset();
    }

    static FrameSpec frame(const View& view = View{}, int width = 256, int height = 256) {
        FrameSpec f;
        f.width = width;
        f.height = height;
        f.camera = cameraMatrices(view, builtinHouse().bounds, double(width) / height);
        return f;
    }

    // Renders, and keeps the frame under build/test-output if the test fails.
    Image render(const FrameSpec& f, const std::string& name) {
        Image image = renderer_->render(f).image;
        outputs_.emplace_back(name, image);
        return image;
    }

    void TearDown() override {
        if (!HasFailure()) return;
        const std::filesystem::path dir = std::filesystem::path(GLSERVE_TEST_OUTPUT_DIR);
        std::filesystem::create_directories(dir);
        for (const auto& [name, image] : outputs_) {
            const auto path = dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                                     "_" + name + ".png");
            std::ofstream(path, std::ios::binary) << encodePng(image);
            std::cerr << "wrote the actual frame to " << path << "\n";
        }
    }

    // Where a model-space point lands in the image (rows top to bottom).
    static glm::ivec2 project(const FrameSpec& f, const glm::dvec3& p) {
        const glm::dvec4 clip = f.camera.projection * f.camera.modelView * glm::dvec4(p, 1.0);
        const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
        return {int((ndc.x * 0.5 + 0.5) * f.width), int((0.5 - ndc.y * 0.5) * f.height)};
    }

    static double luminance(const Image& image, glm::ivec2 p) {
        const std::uint8_t* px = image.at(p.x, p.y);
        return (0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]) / 255.0;
    }

    // Pixels that are not the default background.
    static std::vector<bool> houseMask(const Image& image) {
        std::vector<bool> mask(std::size_t(image.width) * image.height);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const std::uint8_t* p = image.at(x, y);
                mask[std::size_t(y) * image.width + x] = std::abs(p[0] - 26) + std::abs(p[1] - 26) + std::abs(p[2] - 38) > 6;
            }
        return mask;
    }

    // Mean |a - b| over RGB, in [0, 1], over the masked pixels (all if empty).
    static double meanAbsDifference(const Image& a, const Image& b, const std::vector<bool>& mask = {}) {
        double sum = 0.0;
        std::size_t n = 0;
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                if (!mask.empty() && !mask[std::size_t(y) * a.width + x]) continue;
                for (int c = 0; c < 3; ++c) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
                n += 3;
            }
        return n ? sum / double(n) / 255.0 : 0.0;
    }

    static inline std::shared_ptr<EglDisplay> display_;
    static inline std::unique_ptr<Renderer> renderer_;
    std::vector<std::pair<std::string, Image>> outputs_;
};

TEST_F(RenderGLTest, ReportsAnOpenGLES3Context) {
    EXPECT_NE(renderer_->context().glVersion().find("OpenGL ES 3"), std::string::npos) << renderer_->context().glVersion();
    EXPECT_FALSE(renderer_->context().glRenderer().empty());
}

TEST_F(RenderGLTest, BackgroundAtTheCornersHouseAtTheCenter) {
    const FrameSpec f = frame();
    const Image image = render(f, "default");
    const std::uint8_t expected[3] = {26, 26, 38};  // round(255 * (0.1, 0.1, 0.15)), +-1 for GL's conversion
    for (const glm::ivec2 corner : {glm::ivec2(0, 0), glm::ivec2(255, 0), glm::ivec2(0, 255), glm::ivec2(255, 255)}) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(corner.x, corner.y)[c], expected[c], 1) << corner.x << "," << corner.y;
        EXPECT_EQ(image.at(corner.x, corner.y)[3], 255);
    }
    const std::uint8_t* center = image.at(128, 128);
    EXPECT_GT(std::abs(center[0] - expected[0]) + std::abs(center[1] - expected[1]), 60) << "the house must cover the center";
}

TEST_F(RenderGLTest, FrontFaceIsBrightestNearTheHighlight) {
    FrameSpec f = frame();
    f.texture = TextureName::None;
    f.material = Material{};
    f.material->diffuse = glm::dvec3(0.5);
    const Image image = render(f, "untextured");
    const double center = luminance(image, project(f, {0, 0.5, 2}));
    const double corner = luminance(image, project(f, {-0.9, -0.9, 2}));
    // Threshold: the highlight adds at least 0.2 over a corner of the face.
    EXPECT_GT(center - corner, 0.2) << "center " << center << " corner " << corner;
}

TEST_F(RenderGLTest, BrickAndWoodFramesDiffer) {
    FrameSpec f = frame(View{fromYawPitchRoll({30, 20, 0})});
    const Image brick = render(f, "brick");
    f.texture = TextureName::Wood;
    const Image wood = render(f, "wood");
    // Threshold: over the house's pixels, the textures differ by at least 5% of full scale on average.
    EXPECT_GT(meanAbsDifference(brick, wood, houseMask(brick)), 0.05);
}

TEST_F(RenderGLTest, PhongShowsAHighlightGouraudCannot) {
    // The paper's figure 3 argument: the highlight falls between vertices,
    // where only per-fragment lighting can see it.
    FrameSpec f = frame();
    f.texture = TextureName::None;
    f.material = Material{};
    f.material->diffuse = glm::dvec3(0.5);
    const Image phong = render(f, "phong");
    f.shading = Shading::Gouraud;
    const Image gouraud = render(f, "gouraud");
    const glm::ivec2 middle = project(f, {0, 0.5, 2});
    const double p = luminance(phong, middle), g = luminance(gouraud, middle);
    // Thresholds: Phong saturates in the highlight (> 0.95), Gouraud stays at least 0.15 below it.
    EXPECT_GT(p, 0.95);
    EXPECT_GT(p - g, 0.15) << "phong " << p << " gouraud " << g;
}

TEST_F(RenderGLTest, MsaaSmoothsEdgesButKeepsTheInterior) {
    FrameSpec f = frame(View{fromYawPitchRoll({25, 15, 0})});
    const Image aliased = render(f, "msaa0");
    f.msaaSamples = 4;
    const Image smooth = render(f, "msaa4");
    // Interior pixels agree within 2/255; at least 100 edge pixels change by more than 8/255.
    const glm::ivec2 inside = project(f, {0, 0.5, 2});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(aliased.at(inside.x, inside.y)[c], smooth.at(inside.x, inside.y)[c], 2);
    int changed = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x)
            changed += std::abs(aliased.at(x, y)[1] - smooth.at(x, y)[1]) > 8;
    EXPECT_GT(changed, 100);
}

TEST_F(RenderGLTest, RowsComeInImageOrder) {
    // Pan the model up: its pixels move to the top half of the image.
    View up;
    up.offset = {0.0, 2.0};
    const Image image = render(frame(up), "panned-up");
    auto covered = [&](int y0, int y1) {
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < image.width; ++x) n += image.at(x, y)[0] > 60;
        return n;
    };
    EXPECT_GT(covered(0, 128), 4 * covered(128, 256));
}

TEST_F(RenderGLTest, NonSquareFramesKeepTheAspect) {
    // The projection scales x by f / aspect and y by f (f = 1 / tan(fov / 2)); in pixels that is
    // (f / aspect) * W / 2 = f * H / 2 on both axes, so a house must keep its width-to-height ratio
    // in a wide and a tall frame alike. Front view (default: distance 8, fov 45): the silhouette is the
    // front pentagon, 2 wide (x -1..1) and 3 tall (y -1..2) at eye depth 8 - 2 = 6 (the back face is
    // farther, smaller and hidden behind it), so width / height = 2 / 3 in any frame, and the pentagon
    // spans 2 s by 3 s pixels with s = f H / (2 * 6) = 2.41421 H / 12:
    //   400x200: s = 40.237 -> 80.5 x 120.7 px;   200x400: s = 80.474 -> 160.9 x 241.4 px.
    // A renderer that ignored the aspect would draw the wide one 161 x 121 (ratio 4/3, not 2/3).
    // Tolerances: the measured box counts covered pixel centers, within 1 px of the true extent on each
    // axis, so each extent within 1.5 px, and the ratio within 1/80 + 1/120 ~ 2.1% -> 3%.
    // A turned view (yaw 30, pitch 20, distance 12 so that it fits the 200 px side) checks the same against the extents the frame's own projection
    // predicts for the house's vertices, and that both frames' ratios agree.
    const double f = 1.0 / std::tan(22.5 * 3.14159265358979323846 / 180.0);
    struct Box {
        double width, height;
    };
    auto measured = [](const Image& image) {
        const std::vector<bool> mask = houseMask(image);
        int x0 = image.width, x1 = -1, y0 = image.height, y1 = -1;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (mask[std::size_t(y) * image.width + x]) {
                    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
                }
        return Box{double(x1 - x0 + 1), double(y1 - y0 + 1)};
    };
    auto predicted = [](const FrameSpec& fs) {  // the projected vertices' window extents
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const glm::vec3& position : builtinHouse().primitives[0].positions) {
            const glm::dvec4 clip = fs.camera.projection * fs.camera.modelView * glm::dvec4(glm::dvec3(position), 1.0);
            const double x = (clip.x / clip.w * 0.5 + 0.5) * fs.width, y = (clip.y / clip.w * 0.5 + 0.5) * fs.height;
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        return Box{x1 - x0, y1 - y0};
    };
    for (const auto& [name, view] : {std::pair<const char*, View>{"front", View{}},
                                     std::pair<const char*, View>{"turned", View{fromYawPitchRoll({30, 20, 0}), 12.0}}}) {
        FrameSpec wideSpec = frame(view, 400, 200), tallSpec = frame(view, 200, 400);
        wideSpec.texture = tallSpec.texture = TextureName::None;  // white * at least ambient 0.2: never background-like
        const Image wide = render(wideSpec, std::string(name) + "-wide");
        const Image tall = render(tallSpec, std::string(name) + "-tall");
        ASSERT_EQ(wide.width, 400);
        ASSERT_EQ(wide.height, 200);
        ASSERT_EQ(wide.pixels.size(), 400u * 200 * 4);
        ASSERT_EQ(tall.width, 200);
        ASSERT_EQ(tall.height, 400);
        const Box w = measured(wide), t = measured(tall);
        const Box pw = predicted(wideSpec), pt = predicted(tallSpec);
        SCOPED_TRACE(std::string(name) + ": wide " + std::to_string(w.width) + "x" + std::to_string(w.height) +
                     " (predicted " + std::to_string(pw.width) + "x" + std::to_string(pw.height) + "), tall " +
                     std::to_string(t.width) + "x" + std::to_string(t.height) + " (predicted " +
                     std::to_string(pt.width) + "x" + std::to_string(pt.height) + ")");
        EXPECT_NEAR(w.width, pw.width, 1.5);
        EXPECT_NEAR(w.height, pw.height, 1.5);
        EXPECT_NEAR(t.width, pt.width, 1.5);
        EXPECT_NEAR(t.height, pt.height, 1.5);
        const double wideRatio = w.width / w.height, tallRatio = t.width / t.height;
        EXPECT_NEAR(wideRatio / (pw.width / pw.height), 1.0, 0.03);
        EXPECT_NEAR(tallRatio / (pt.width / pt.height), 1.0, 0.03);
        EXPECT_NEAR(wideRatio / tallRatio, 1.0, 0.03);
        if (std::string(name) == "front") {
            // The hand values above, not the projection's.
            const double sWide = f * 200 / 12, sTall = f * 400 / 12;
            EXPECT_NEAR(w.width, 2 * sWide, 1.5);
            EXPECT_NEAR(w.height, 3 * sWide, 1.5);
            EXPECT_NEAR(t.width, 2 * sTall, 1.5);
            EXPECT_NEAR(t.height, 3 * sTall, 1.5);
            EXPECT_NEAR(wideRatio / (2.0 / 3.0), 1.0, 0.03);
            EXPECT_NEAR(tallRatio / (2.0 / 3.0), 1.0, 0.03);
        }
    }
}

TEST_F(RenderGLTest, RefusesFramesBeyondTheContextsLimits) {
    FrameSpec f = frame();
    f.msaaSamples = renderer_->maxSamples() + 1;
    EXPECT_THROW(renderer_->render(f), RenderError);
    f = frame(View{}, 0, 16);
    EXPECT_THROW(renderer_->render(f), RenderError);
}

TEST_F(RenderGLTest, SameFrameTwiceIsIdentical) {
    const FrameSpec f = frame(View{fromYawPitchRoll({10, 10, 10})});
    EXPECT_EQ(render(f, "first"), render(f, "second"));
}

TEST_F(RenderGLTest, DevicePlatformRendersTheSameFrame) {
    // On a GPU machine this is the GPU; on Mesa it is the software device, the
    // same llvmpipe by another EGL path. Either way, the code above the
    // display must not care.
    std::shared_ptr<EglDisplay> device;
    try {
        device = EglDisplay::open(EglPlatform::Device);
    } catch (const GlContextError& e) {
        GTEST_SKIP() << "no EGL device platform here: " << e.what();
    }
    if (device->platform() == display_->platform()) GTEST_SKIP() << "the default display is already the device";
    const FrameSpec f = frame(View{fromYawPitchRoll({30, 20, 0})});
    const Image surfaceless = render(f, "default-platform");
    Image other;
    {
        Renderer deviceRenderer(device, {&builtinHouse()});
        other = deviceRenderer.render(f).image;
    }
    outputs_.emplace_back("device-platform", other);
    if (renderer_->context().glRenderer().find("llvmpipe") != std::string::npos)
        EXPECT_EQ(other, surfaceless);  // same rasterizer: same bytes
    else
        EXPECT_LT(meanAbsDifference(other, surfaceless), 2.0 / 255);
}

}  // namespace
}  // namespace glserve
