// The GL frames against the double-precision CPU reference, with stated tolerances.
#include <gtest/gtest.h>

#include <memory>

#include "model/paper_mesh.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

class ReferenceGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { renderer_ = std::make_unique<Renderer>(EglDisplay::open(EglPlatform::Auto), std::vector<const Model*>{&builtinHouse()}); }
    static void TearDownTestSuite() { renderer_.reset(); }
    static inline std::unique_ptr<Renderer> renderer_;
};

TEST_F(ReferenceGLTest, PhongBilinearNoMsaaMatchesTheReferenceOverEveryView) {
    // The accuracy claim: interior max |error| <= 2/255 and PSNR >= 45 dB, every view.
    for (const auto& [name, view] : accuracyViews()) {
        FrameSpec f = accuracyFrame(view, 256, 256);
        f.filter = TextureFilter::Bilinear;
        const Image gl = renderer_->render(f).image;
        const ReferenceFrame single = renderReference(builtinHouse(), f, 1);
        const FrameError e = compareWithReference(gl, single, single);
        // On a failure below: build/<preset>/test-output/ReferenceGLTest.<test>.<view>.{actual,expected,diff}.png
        const Image expected = test_support::imageFromColors(single.width, single.height, single.color);
        const test_support::ImageFailureDump dump(name, gl, expected);
        SCOPED_TRACE(name + ": interior " + describe(e.interior) + "; edge " + describe(e.edge));
        ASSERT_GT(e.interior.pixels, 100u);
        EXPECT_LE(e.interior.maxAbs, 2.0 / 255 + 1e-9);
        EXPECT_GE(e.interior.psnrDb, 45.0);
    }
}

}  // namespace
}  // namespace glserve
