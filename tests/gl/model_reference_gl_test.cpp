// Loaded models on the GL against the double-precision CPU reference: the accuracy claim of issue 10, item 9.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "model/paper_mesh.h"
#include "codec/image_decode.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

Model load(const std::string& path) {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return loadModel(path, options);
}

// A renderer per model, so that FrameSpec::model is 0 for each, as modelAccuracyFrame gives.
class ModelReferenceGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        bunny_ = std::make_unique<Model>(load(kBunny));
        box_ = std::make_unique<Model>(load(kBox));
        engine_ = std::make_unique<Model>(load(kEngine));
        display_ = EglDisplay::open(EglPlatform::Auto);
    }
    static void TearDownTestSuite() {
        display_.reset();
        bunny_.reset();
        box_.reset();
        engine_.reset();
    }

    // The accuracy claim at every view: interior max |error| <= 2/255 and PSNR >= 45 dB, no MSAA, bilinear.
    static void expectAccurate(const Model& model, int minInteriorPixels) {
        Renderer renderer(display_, {&model});
        const int side = 256;
        const std::vector<ModelView> views = modelAccuracyViews(model.bounds, side, side);
        ASSERT_GE(views.size(), 10u);
        for (const ModelView& view : views) {
            FrameSpec f = modelAccuracyFrame(model, view, side, side);
            f.filter = TextureFilter::Bilinear;
            const Image gl = renderer.render(f).image;
            const ReferenceFrame single = renderReference(model, f, 1);
            const FrameError e = compareWithReference(gl, single, single);
            // On a failure: build/<preset>/test-output/ModelReferenceGLTest.<test>.<view>.{actual,expected,diff}.png
            const Image expected = test_support::imageFromColors(single.width, single.height, single.color);
            const test_support::ImageFailureDump dump(view.name, gl, expected);
            const std::string line = model.name + " " + view.name + (view.overrideMaterial ? " (specular material)" : "") +
                                     ": interior " + describe(e.interior) + "; edge " + describe(e.edge);
            std::printf("%s\n", line.c_str());  // the measured figures, for docs/accuracy.md
            SCOPED_TRACE(line);
            EXPECT_GE(e.interior.pixels, static_cast<std::size_t>(minInteriorPixels));
            EXPECT_LE(e.interior.maxAbs, 2.0 / 255 + 1e-9);
            EXPECT_GE(e.interior.psnrDb, 45.0);
        }
    }

    static inline std::unique_ptr<Model> bunny_, box_, engine_;
    static inline std::shared_ptr<EglDisplay> display_;
};

TEST_F(ModelReferenceGLTest, BunnyMatchesTheReferenceOverEveryView) {
    // 69,666 triangles, normals computed at load (smooth), white, its own (MTL-less) material or a specular one.
    expectAccurate(*bunny_, 1000);
}

TEST_F(ModelReferenceGLTest, TexturedGltfBoxMatchesTheReferenceOverEveryView) {
    // The base color texture through the same float mip chain, glTF's v flipped at load.
    expectAccurate(*box_, 1000);
}

TEST_F(ModelReferenceGLTest, EngineGlbMatchesTheReferenceOverEveryView) {
    // 121,496 triangles once 82 nodes instance 29 meshes, 115 primitives, 34 materials with
    // highlights from their roughness: node transforms and per-primitive materials, as loaded.
    // Many small parts and seams: the far view keeps about 440 interior pixels.
    expectAccurate(*engine_, 300);
}

}  // namespace
}  // namespace glserve
