// aa "auto" chosen per frame (Renderer::resolvedAntialiasing): over each sample's 13 accuracy
// views, its edge error against the 8x8-supersampled reference is within MSAA 4's plus 0.5/255.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "codec/image_decode.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "testing/shape_gen.h"

namespace glserve {
namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Measured {
    std::vector<double> autoEdge, msaa4Edge;
    int gpaaPicked = 0, ssaaPicked = 0;
};

Measured measure(const Model& model, const std::shared_ptr<EglDisplay>& display) {
    Renderer renderer(display, {&model});
    Measured m;
    const int side = 256;
    for (const ModelView& view : modelAccuracyViews(model.bounds, side, side)) {
        FrameSpec f = modelAccuracyFrame(model, view, side, side);
        f.filter = TextureFilter::Bilinear;
        const ReferenceFrame truth = renderReference(model, f, 8);
        const auto edge = [&](Antialiasing method, int samples) {
            FrameSpec g = f;
            g.antialiasing = method;
            g.msaaSamples = samples;
            const RenderedFrame r = renderer.render(g);
            return std::pair{compareWithReference(r.image, truth, truth).edge.rmse, r};
        };
        const auto [msaa4, m4] = edge(Antialiasing::Msaa, 4);
        const auto [gpaa, gp] = edge(Antialiasing::Gpaa, 0);
        const auto [automatic, au] = edge(Antialiasing::Auto, 0);
        const DrawEstimate e = renderer.estimate(f);
        const bool pickedGpaa = au.antialiasing.method == Antialiasing::Gpaa;
        m.gpaaPicked += pickedGpaa;
        m.ssaaPicked += au.antialiasing.method == Antialiasing::Ssaa2;
        m.autoEdge.push_back(automatic);
        m.msaa4Edge.push_back(msaa4);
        std::printf("%s %-16s %6.3f seams/px %6.3f tri/px  edge RMSE gpaa %5.2f msaa4 %5.2f auto %5.2f (%s)  ms gpaa %.2f msaa4 %.2f auto %.2f\n",
                    model.name.c_str(), view.name.c_str(), double(e.seams) / e.pixels, double(e.triangles) / e.pixels, gpaa * 255, msaa4 * 255,
                    automatic * 255, std::string(antialiasingName(au.antialiasing)).c_str(), gp.drawMs + gp.resolveMs, m4.drawMs + m4.resolveMs,
                    au.drawMs + au.resolveMs);
    }
    return m;
}

class AutoAntialiasingGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { display_ = EglDisplay::open(EglPlatform::Auto); }
    static void TearDownTestSuite() { display_.reset(); }
    // Returns at how many of the views auto drew gpaa and SSAA 2x2.
    static std::pair<int, int> expectWithinMsaa4(const Model& model) {
        const Measured m = measure(model, display_);
        EXPECT_LE(median(m.autoEdge), median(m.msaa4Edge) + 0.5 / 255)
            << model.name << ": median edge RMSE auto " << median(m.autoEdge) * 255 << "/255, msaa4 "
            << median(m.msaa4Edge) * 255 << "/255 (gpaa picked at " << m.gpaaPicked << ", ssaa2 at " << m.ssaaPicked
            << " of 13 views)";
        return {m.gpaaPicked, m.ssaaPicked};
    }
    static inline std::shared_ptr<EglDisplay> display_;
};

Model load(const std::string& path) {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return loadModel(path, options);
}

// Full detail (the accuracy views' lod.level 0), 256x256: what the rule was measured on. Smooth
// surfaces and a box draw gpaa (the bunny's far view, 9.9 triangles a pixel, SSAA 2x2); the engine
// SSAA 2x2 at every view (1.9 to 17 triangles a pixel), the faceted samples SSAA 2x2 or MSAA 4 by
// their triangles a pixel (kSsaaTrianglesPerPixel).
TEST_F(AutoAntialiasingGLTest, EverySampleWithinMsaa4sEdgeError) {
    const std::string assimp = "/usr/share/assimp/models/";
    EXPECT_GE(expectWithinMsaa4(load("/usr/share/glmark2/models/bunny.obj")).first, 11);
    EXPECT_EQ(expectWithinMsaa4(load(assimp + "glTF2/BoxTextured-glTF/BoxTextured.gltf")).first, 13);
    EXPECT_EQ(expectWithinMsaa4(sphereModel(5)).first, 13);
    EXPECT_EQ(expectWithinMsaa4(load(assimp + "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb")), std::pair(0, 13));
    for (const std::string& path : {assimp + "OBJ/spider.obj", assimp + "STL/3DSMaxExport.STL",
                                   std::string("/usr/share/glmark2/models/horse.3ds"), assimp + "PLY/Wuson.ply"})
        expectWithinMsaa4(load(path));
}

}  // namespace
}  // namespace glserve
