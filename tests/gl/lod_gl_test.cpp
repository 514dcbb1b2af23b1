// Level of detail and culling on the real GL: the level each frame selects, same bytes for the same frame, culling that changes no pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

#include "model/paper_mesh.h"
#include "codec/image_decode.h"
#include "model/camera.h"
#include "testing/image_diff.h"
#include "testing/shape_gen.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

// One quad in the z = 0 plane facing +z, with a material that is double-sided or not.
Model quad(bool doubleSided) {
    Model m;
    Primitive p;
    p.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    p.normals.assign(4, {0, 0, 1});
    p.indices = {0, 1, 2, 0, 2, 3};
    m.primitives.push_back(p);
    PhongMaterial material;
    material.doubleSided = doubleSided;
    m.materials.push_back(material);
    m.bounds = {{-1, -1, 0}, {1, 1, 0}};
    return m;
}

class LodGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (!std::filesystem::exists(kBunny) || !std::filesystem::exists(kEngine)) return;
        ModelLoadOptions options;
        options.decodeImage = textureImageDecoder();
        models_.push_back(loadModel(kBunny, options));
        models_.push_back(loadModel(kEngine, options));
        models_.push_back(quad(false));
        models_.push_back(quad(true));
        models_.push_back(sphereModel(5));  // closed, single-sided
        Model bunnyLevelsWhole = models_[0];  // the same bunny, its coarser levels without clusters
        for (Primitive& p : bunnyLevelsWhole.primitives)
            for (LodLevel& lod : p.lods) lod.clusters.clear();
        models_.push_back(std::move(bunnyLevelsWhole));
        display_ = EglDisplay::open(EglPlatform::Auto);
        std::vector<const Model*> pointers;
        for (const Model& m : models_) pointers.push_back(&m);
        renderer_ = std::make_unique<Renderer>(display_, pointers);
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        display_.reset();
        models_.clear();
    }
    void SetUp() override {
        if (!renderer_) GTEST_SKIP() << "sample models missing (glmark2-data, assimp-testmodels)";
    }

    // Model `index` at `scale` times its framing distance (the server's default view), 512x512, no MSAA.
    static FrameSpec frame(int index, double scale = 1.0, const View& base = View{}) {
        const Bounds& b = models_[static_cast<std::size_t>(index)].bounds;
        View view = base;
        view.distance = scale * b.radius() / std::sin(glm::radians(view.fovDegrees) / 2);
        FrameSpec f;
        f.model = index;
        f.camera = cameraMatrices(view, b, 1.0);
        return f;
    }

    static inline std::vector<Model> models_;
    static inline std::shared_ptr<EglDisplay> display_;
    static inline std::unique_ptr<Renderer> renderer_;
};

TEST_F(LodGLTest, ForcedLevelsDrawTheirTriangles) {
    const Primitive& bunny = models_[0].primitives[0];
    FrameSpec f = frame(0);
    f.lod.level = 0;
    f.lod.backFaceCull = false;  // so that no cluster is culled: the whole level goes to GL
    RenderedFrame full = renderer_->render(f);
    EXPECT_EQ(full.draw.triangles, bunny.indices.size() / 3);
    EXPECT_EQ(full.draw.fullTriangles, bunny.indices.size() / 3);
    ASSERT_EQ(full.draw.levels.size(), 1u);
    EXPECT_EQ(full.draw.maxProjectedError, 0.0);
    for (std::size_t k = 1; k <= bunny.lods.size(); ++k) {
        f.lod.level = static_cast<int>(k);
        const RenderedFrame r = renderer_->render(f);
        EXPECT_EQ(r.draw.triangles, bunny.lods[k - 1].indices.size() / 3) << "level " << k;
        ASSERT_EQ(r.draw.levels.size(), k + 1);
        EXPECT_EQ(r.draw.levels[k], 1);
    }
    f.lod.level = 60;  // past the chain: its coarsest
    EXPECT_EQ(renderer_->render(f).draw.triangles, bunny.lods.back().indices.size() / 3);
}

TEST_F(LodGLTest, AutomaticChoiceKeepsTheProjectedErrorAndCoarsensWithDistance) {
    std::size_t previous = SIZE_MAX;
    for (double scale : {0.8, 1.0, 2.0, 4.0, 8.0, 16.0}) {
        FrameSpec f = frame(0, scale);
        const RenderedFrame r = renderer_->render(f);
        SCOPED_TRACE("distance x" + std::to_string(scale));
        // A level drawn with its normal map may have lod.mappedErrorScale times the error.
        EXPECT_LE(r.draw.maxProjectedError, r.draw.normalMapped > 0 ? f.lod.mappedErrorScale : 1.0);
        EXPECT_LE(r.draw.triangles, previous) << "farther away, never more triangles";
        previous = r.draw.triangles;
        f.lod.normalMaps = false;
        const RenderedFrame plain = renderer_->render(f);
        EXPECT_LE(plain.draw.maxProjectedError, 1.0);
        EXPECT_EQ(plain.draw.normalMapped, 0);
        EXPECT_LE(r.draw.triangles, plain.draw.triangles) << "a mapped level is never chosen finer";
    }
    const RenderedFrame near = renderer_->render(frame(0, 1.0));
    EXPECT_LT(near.draw.triangles, models_[0].primitives[0].indices.size() / 2)
        << "at the default framing, 1 px allows a coarser level than full detail";
    EXPECT_LT(renderer_->render(frame(0, 4.0)).draw.triangles, near.draw.triangles / 4);
    // A looser bound never draws more.
    FrameSpec loose = frame(0);
    loose.lod.maxPixelError = 4.0;
    EXPECT_LT(renderer_->render(loose).draw.triangles, near.draw.triangles);
    FrameSpec exact = frame(0);
    exact.lod.maxPixelError = 0.0;
    exact.lod.backFaceCull = false;  // level 0 whole, none of its clusters culled
    EXPECT_EQ(renderer_->render(exact).draw.levels, std::vector<int>{1});
    EXPECT_EQ(renderer_->render(exact).draw.triangles, models_[0].primitives[0].indices.size() / 3);
}

TEST_F(LodGLTest, TheDefaultChoiceStaysCloseToFullDetail) {
    FrameSpec f = frame(0);
    const RenderedFrame automatic = renderer_->render(f);
    f.lod.normalMaps = false;
    const RenderedFrame plain = renderer_->render(f);
    f.lod.level = 0;
    const Image full = renderer_->render(f).image;
    const ImageDiff d = diffImages(automatic.image, full), p = diffImages(plain.image, full);
    // The bunny's default choice is a normal-mapped level (3, measured 44.4 dB)
    // coarser than the plain choice (1, 43.7 dB).
    EXPECT_EQ(automatic.draw.normalMapped, 1);
    EXPECT_LT(automatic.draw.triangles, plain.draw.triangles);
    EXPECT_GT(d.psnrDb, 39.5) << "rmse " << d.rmse * 255 << "/255";
    EXPECT_GT(p.psnrDb, 35.0) << "rmse " << p.rmse * 255 << "/255";
}

// A coarse level drawn with its baked normal map shades like full detail: 6-9
// dB closer at levels 3 and 4 (bench/lod). Turned as well as head-on, so that the map's
// model-space normals must go through the normal matrix.
TEST_F(LodGLTest, NormalMapsBringCoarseLevelsNearFullDetail) {
    for (const View& base : {View{}, View{fromYawPitchRoll({60, 20, 0})}}) {
        FrameSpec f = frame(0, 1.0, base);
        f.lod.level = 0;
        const Image full = renderer_->render(f).image;
        for (int level : {3, 4}) {
            f.lod.level = level;
            const RenderedFrame mapped = renderer_->render(f);
            f.lod.normalMaps = false;
            const RenderedFrame plain = renderer_->render(f);
            f.lod.normalMaps = true;
            EXPECT_EQ(mapped.draw.normalMapped, 1);
            EXPECT_EQ(plain.draw.normalMapped, 0);
            EXPECT_EQ(mapped.draw.triangles, plain.draw.triangles);
            const double with = diffImages(mapped.image, full).psnrDb, without = diffImages(plain.image, full).psnrDb;
            EXPECT_GT(with, without + 5.0) << "level " << level;
            EXPECT_GT(with, level == 3 ? 40.0 : 37.0) << "level " << level;  // measured 41.8-44.4, 38.5-40.2
        }
    }
}

// The same against what shares nothing with the bake, the maps or GL: the
// double-precision CPU reference of the full mesh.
TEST_F(LodGLTest, ANormalMappedLevelIsNearTheReferenceOfFullDetail) {
    FrameSpec f = frame(0, 1.0, View{fromYawPitchRoll({-30, 15, 0})});
    f.lod.level = 3;
    const Image reference = quantized(renderReference(models_[0], f, 1));
    const RenderedFrame mapped = renderer_->render(f);
    ASSERT_EQ(mapped.draw.normalMapped, 1);
    EXPECT_GT(diffImages(mapped.image, reference).psnrDb, 41.0);  // measured 43.4
    // With MSAA 4 (a model's default) the map gains less: full detail's
    // sub-pixel triangles are each shaded at their own samples, the coarse
    // level once a pixel (measured 39.8 against 35.9 dB without the map).
    f.msaaSamples = 4;
    const Image msaa = renderer_->render(f).image;
    f.lod.normalMaps = false;
    const Image plainMsaa = renderer_->render(f).image;
    f.lod.level = 0;
    const Image fullMsaa = renderer_->render(f).image;
    EXPECT_GT(diffImages(msaa, fullMsaa).psnrDb, diffImages(plainMsaa, fullMsaa).psnrDb + 2.0);
}

TEST_F(LodGLTest, TheSameFrameGivesTheSameLevelsAndBytes) {
    for (int model : {0, 1}) {
        const FrameSpec f = frame(model, 1.3, View{fromYawPitchRoll({25, 10, 0})});
        const RenderedFrame a = renderer_->render(f);
        renderer_->render(frame(model, 5.0));  // something else in between
        const RenderedFrame b = renderer_->render(f);
        EXPECT_EQ(a.draw.levels, b.draw.levels);
        EXPECT_EQ(a.draw.triangles, b.draw.triangles);
        EXPECT_EQ(a.image, b.image) << "model " << model;
    }
}

TEST_F(LodGLTest, FrustumCullingSkipsPrimitivesAndChangesNoPixel) {
    // A close-up of the engine, a quarter of the way off centre.
    View close;
    close.offset = {models_[1].bounds.radius() * 0.4, 0.0};
    FrameSpec f = frame(1, 0.3, close);
    f.lod.level = 0;
    const RenderedFrame culled = renderer_->render(f);
    f.lod.frustumCull = false;
    const RenderedFrame all = renderer_->render(f);
    EXPECT_EQ(all.draw.primitivesCulled, 0);
    // Its primitives are one per material (model/merge_primitives.h), most spread over the whole
    // engine: 4 of 34 lie outside this view (measured), the clusters cull inside the rest.
    EXPECT_GE(culled.draw.primitivesCulled, 3);
    EXPECT_GT(culled.draw.clustersCulled, 0);
    EXPECT_LT(culled.draw.triangles, all.draw.triangles);
    EXPECT_EQ(culled.image, all.image) << "a culled primitive had pixels in the frame";
    // The whole engine in view: nothing culled.
    EXPECT_EQ(renderer_->render(frame(1)).draw.primitivesCulled, 0);
}

TEST_F(LodGLTest, CoarseLevelsAreCulledByTheirClustersAndChangeNoPixel) {
    // A close-up of the bunny, off centre: every level forced in turn, drawn
    // with its clusters and by the copy whose coarser levels have none.
    const Primitive& bunny = models_[0].primitives[0];
    View close{fromYawPitchRoll({-40, 25, 0})};
    close.offset = {models_[0].bounds.radius() * 0.4, 0.0};
    int clusteredLevels = 0, mappedLevels = 0;
    for (std::size_t k = 1; k <= bunny.lods.size(); ++k) {
        FrameSpec f = frame(0, 0.3, close);
        f.lod.level = static_cast<int>(k);
        FrameSpec whole = f;
        whole.model = 5;
        const RenderedFrame a = renderer_->render(f), b = renderer_->render(whole);
        EXPECT_EQ(a.image, b.image) << "level " << k << ": a culled cluster had pixels in the frame";
        EXPECT_EQ(b.draw.clustersCulled, 0);
        if (bunny.lods[k - 1].clusters.empty()) {
            EXPECT_EQ(a.draw.triangles, b.draw.triangles);
            continue;
        }
        ++clusteredLevels;
        mappedLevels += a.draw.normalMapped;
        EXPECT_LE(a.draw.triangles, b.draw.triangles) << "level " << k;
        // Levels 1-4 lie along a Morton curve (ClusterOrder::Coherent: their
        // file order is 2.1-5 times looser), level 5 in the file's order, which
        // culls nothing here. Measured: 46%, 58%, 73% and 85% of levels 1-4 drawn.
        if (k <= 4) {
            EXPECT_GT(a.draw.clustersCulled, 0) << "level " << k;
            EXPECT_LT(double(a.draw.triangles), (k == 1 ? 0.55 : 0.9) * double(b.draw.triangles)) << "level " << k;
        }
    }
    // Levels 1-5 have 2,048 triangles or more; 2-5 are drawn with their normal maps.
    EXPECT_GE(clusteredLevels, 5);
    EXPECT_GE(mappedLevels, 3);
}

TEST_F(LodGLTest, BackFacesAreCulledOnlyForSingleSidedMaterials) {
    // Seen from behind (yaw 180), the single-sided quad vanishes, the double-sided one is lit.
    const View behind{fromYawPitchRoll({180, 0, 0})};
    const FrameSpec single = frame(2, 1.5, behind), twoSided = frame(3, 1.5, behind);
    const std::uint8_t* bg = nullptr;
    const Image a = renderer_->render(single).image, b = renderer_->render(twoSided).image;
    bg = a.at(a.width / 2, a.height / 2);
    EXPECT_EQ(bg[0], std::lround(single.background.r * 255)) << "a single-sided face seen from behind is culled";
    EXPECT_GT(b.at(b.width / 2, b.height / 2)[0], bg[0] + 20) << "a double-sided face seen from behind is drawn, lit";
    FrameSpec noCull = single;
    noCull.lod.backFaceCull = false;
    EXPECT_EQ(renderer_->render(noCull).image, b) << "without culling the single-sided quad draws as the double-sided";
    // A closed mesh: culling its back faces changes no pixel (the engine's parts are not all closed: it would).
    FrameSpec box = frame(4, 1.0, View{fromYawPitchRoll({30, 20, 0})});
    box.lod.level = 0;
    const Image culled = renderer_->render(box).image;
    box.lod.backFaceCull = false;
    EXPECT_EQ(renderer_->render(box).image, culled);
    // The bunny: an OBJ (double-sided by default) but watertight, so its back faces are culled, all but invisibly.
    ASSERT_TRUE(models_[0].primitives[0].closedOutward);
    for (int level : {0, -1}) {
        FrameSpec bunny = frame(0, 1.0, View{fromYawPitchRoll({-40, 25, 0})});
        bunny.lod.level = level;
        const Image withCulling = renderer_->render(bunny).image;
        bunny.lod.backFaceCull = false;
        const Image without = renderer_->render(bunny).image;
        const ImageDiff d = diffImages(withCulling, without);
        std::size_t differ = 0;
        for (int y = 0; y < without.height; ++y)
            for (int x = 0; x < without.width; ++x)
                differ += std::memcmp(without.at(x, y), withCulling.at(x, y), 3) != 0;
        // Only a depth tie on the silhouette, where a back face meets a front one edge-on, may go either way.
        EXPECT_LE(differ, 8u) << "level " << level << ": max " << d.maxAbs * 255 << "/255, " << d.over2 * 100 << "% over 2/255";
    }
}

}  // namespace
}  // namespace glserve
